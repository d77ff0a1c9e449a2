#include "hexnav/common/files.hpp"

#include <unistd.h>

#include <fstream>
#include <string>
#include <system_error>

namespace hexnav {

Result<bool> write_file_atomic(const std::filesystem::path& file, std::string_view content) {
  std::filesystem::path tmp = file;
  tmp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Error{file.string(), "cannot write the file"};
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return Error{file.string(), "cannot write the file"};
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Error{file.string(), "cannot write the file: " + ec.message()};
  }
  return true;
}

}  // namespace hexnav
