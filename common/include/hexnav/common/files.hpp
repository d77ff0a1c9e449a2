#pragma once

#include <filesystem>
#include <string_view>

#include "hexnav/common/result.hpp"

namespace hexnav {

// Writes the whole file or nothing: a temporary file beside it, renamed over it on success,
// so a failed or interrupted run never leaves a half-written output behind. The Error's where
// is the file.
Result<bool> write_file_atomic(const std::filesystem::path& file, std::string_view content);

}  // namespace hexnav
