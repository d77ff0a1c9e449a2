#pragma once
// Child processes and scratch directories for tests that run hexnav's executables. The
// launcher is hexnav::ChildProcess (common/), the one `hexnav mission` starts its services with.

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/common/child_process.hpp"

namespace hexnav::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory under the system temp dir, removed with everything in it (kept when
// HEXNAV_KEEP_TEST_DIRS is set, for looking at a failure).
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "hexnav-test-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    if (std::getenv("HEXNAV_KEEP_TEST_DIRS") != nullptr) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A service or tool a test runs: hexnav::ChildProcess (stdin /dev/null, stdout and stderr
// appended to `log`, `env` on top of the test's environment, killed and reaped if still running
// when destroyed), plus what tests ask of its log.
class Process {
 public:
  Process(const std::filesystem::path& exe, const std::vector<std::string>& args, const std::filesystem::path& log,
          const std::map<std::string, std::string>& env = {})
      : log_(log), child_(exe, options(args, log, env)) {}

  pid_t pid() const { return child_.pid(); }
  bool running() { return child_.running(); }
  // The exit status once it exited: the code, or 128 + signal when a signal ended it.
  std::optional<int> status() { return child_.status(); }
  // Waits up to timeout for it to exit; its status, or nullopt when it is still running.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) { return child_.wait_exit(timeout); }
  void signal(int sig) { child_.signal(sig); }
  // SIGTERM, then SIGKILL after grace; the exit status.
  std::optional<int> stop(std::chrono::milliseconds grace = std::chrono::seconds(5)) { return child_.stop(grace); }
  std::string log() const { return read_text(log_); }
  // Waits until the log contains text (or the process exits, or timeout); true when found.
  bool wait_for_log(const std::string& text, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (log().find(text) != std::string::npos) return true;
      if (!running() || std::chrono::steady_clock::now() >= end) return log().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

 private:
  static ChildProcess::Options options(const std::vector<std::string>& args, const std::filesystem::path& log,
                                       const std::map<std::string, std::string>& env) {
    ChildProcess::Options o;
    o.args = args;
    o.env = env;
    o.out = log;
    o.append = true;
    return o;
  }

  std::filesystem::path log_;
  ChildProcess child_;
};

}  // namespace hexnav::test
