#pragma once
// Child processes for tests that run hexnav's executables: spawned without a shell, stdout and
// stderr into one log file (no pipe can fill up and block the child), stdin from /dev/null,
// extra environment variables on top of the test's own. A Process still running when it is
// destroyed is killed (SIGKILL) and reaped: a failing test never leaves services behind.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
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

extern char** environ;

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

class Process {
 public:
  Process(const std::filesystem::path& exe, const std::vector<std::string>& args, const std::filesystem::path& log,
          const std::map<std::string, std::string>& env = {})
      : log_(log) {
    std::vector<std::string> env_storage;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      const auto eq = kv.find('=');
      if (eq != std::string::npos && env.count(kv.substr(0, eq)) != 0) continue;
      env_storage.push_back(kv);
    }
    for (const auto& [k, v] : env) env_storage.push_back(k + "=" + v);
    std::vector<char*> envp;
    for (auto& s : env_storage) envp.push_back(s.data());
    envp.push_back(nullptr);

    std::vector<std::string> storage{exe.string()};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : storage) argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    const int rc = posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + exe.string());
  }
  ~Process() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      wait_exit(std::chrono::seconds(5));
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    poll();
    return !status_.has_value() && pid_ > 0;
  }
  // The exit status once it exited: the code, or 128 + signal when a signal ended it.
  std::optional<int> status() {
    poll();
    return status_;
  }
  // Waits up to timeout for it to exit; its status, or nullopt when it is still running.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!status().has_value() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return status_;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }
  // SIGTERM, then SIGKILL after grace; the exit status.
  std::optional<int> stop(std::chrono::milliseconds grace = std::chrono::seconds(5)) {
    signal(SIGTERM);
    if (auto s = wait_exit(grace)) return s;
    signal(SIGKILL);
    return wait_exit(std::chrono::seconds(5));
  }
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
  void poll() {
    if (status_ || pid_ <= 0) return;
    int ws = 0;
    if (::waitpid(pid_, &ws, WNOHANG) == pid_) status_ = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
  }

  std::filesystem::path log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace hexnav::test
