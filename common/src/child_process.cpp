#include "hexnav/common/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <thread>

extern char** environ;

namespace hexnav {

namespace {

// Owns the posix_spawn attribute objects for the one call that uses them.
struct SpawnSetup {
  posix_spawn_file_actions_t files{};
  posix_spawnattr_t attr{};
  SpawnSetup() {
    posix_spawn_file_actions_init(&files);
    posix_spawnattr_init(&attr);
  }
  ~SpawnSetup() {
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&files);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

int decode(int wstatus) { return WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus); }

}  // namespace

Result<std::unique_ptr<ChildProcess>> ChildProcess::start(const std::filesystem::path& exe, const Options& options) {
  try {
    return std::make_unique<ChildProcess>(exe, options);
  } catch (const std::system_error& e) {
    return Error{"", e.what(), ErrorKind::io};
  }
}

ChildProcess::ChildProcess(const std::filesystem::path& exe, const Options& o) {
  // The files are opened here, not by posix_spawn's file actions: a log that cannot be opened
  // is then an error naming it, not a child that dies before exec with an unexplained status.
  const int mode = O_WRONLY | O_CREAT | O_CLOEXEC | (o.append ? O_APPEND : O_TRUNC);
  const auto open_log = [&](const std::filesystem::path& p) {
    const int fd = ::open(p.c_str(), mode, 0644);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot start " + exe.string() + ": " + p.string());
    return fd;
  };
  const int out_fd = o.out.empty() ? -1 : open_log(o.out);
  int err_fd = -1;
  try {
    err_fd = o.err.empty() ? -1 : open_log(o.err);
  } catch (...) {
    if (out_fd >= 0) ::close(out_fd);
    throw;
  }

  SpawnSetup s;
  posix_spawn_file_actions_addopen(&s.files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (out_fd >= 0) posix_spawn_file_actions_adddup2(&s.files, out_fd, STDOUT_FILENO);
  if (err_fd >= 0) {
    posix_spawn_file_actions_adddup2(&s.files, err_fd, STDERR_FILENO);
  } else if (out_fd >= 0) {
    posix_spawn_file_actions_adddup2(&s.files, STDOUT_FILENO, STDERR_FILENO);
  }
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&s.attr, &none);
  posix_spawnattr_setsigdefault(&s.attr, &defaults);
  posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<std::string> argv_storage{exe.string()};
  argv_storage.insert(argv_storage.end(), o.args.begin(), o.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv = *e;
    const auto eq = kv.find('=');
    if (eq != std::string::npos && o.env.count(kv.substr(0, eq)) != 0) continue;
    env_storage.push_back(kv);
  }
  for (const auto& [k, v] : o.env) env_storage.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);

  const int rc = posix_spawn(&pid_, exe.c_str(), &s.files, &s.attr, argv.data(), envp.data());
  if (out_fd >= 0) ::close(out_fd);
  if (err_fd >= 0) ::close(err_fd);
  if (rc != 0) {
    pid_ = -1;
    throw std::system_error(rc, std::generic_category(), "cannot start " + exe.string());
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait_exit(std::chrono::seconds(5));
  }
}

void ChildProcess::poll() {
  if (status_ || pid_ <= 0) return;
  int ws = 0;
  if (::waitpid(pid_, &ws, WNOHANG) == pid_) status_ = decode(ws);
}

bool ChildProcess::running() {
  poll();
  return pid_ > 0 && !status_;
}

std::optional<int> ChildProcess::status() {
  poll();
  return status_;
}

std::optional<int> ChildProcess::wait_exit(std::chrono::milliseconds timeout) {
  // waitpid has no timeout; a 10 ms poll of it is what a caller's deadline needs.
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return status();
}

int ChildProcess::wait() {
  while (running()) {
    int ws = 0;
    const pid_t r = ::waitpid(pid_, &ws, 0);
    if (r == pid_) status_ = decode(ws);
    if (r < 0 && errno != EINTR) break;  // not our child any more (ECHILD): nothing to wait for
  }
  return status_.value_or(-1);
}

void ChildProcess::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

std::optional<int> ChildProcess::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  if (auto st = wait_exit(grace)) return st;
  killed_ = true;
  signal(SIGKILL);
  return wait_exit(std::chrono::seconds(5));
}

}  // namespace hexnav
