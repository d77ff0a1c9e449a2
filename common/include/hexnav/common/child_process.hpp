#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/result.hpp"

namespace hexnav {

// A child process: `hexnav mission`'s three services, and the executables tests run. One
// launcher so that every child is started the same safe way:
// - posix_spawn, no shell: arguments reach the program as given;
// - stdin from /dev/null: a child never waits on, or steals, the parent's input;
// - stdout and stderr into files (or the parent's): no pipe can fill up and block the child;
// - an empty signal mask and default SIGINT/SIGTERM/SIGPIPE, whatever the parent blocks or
//   ignores (a service's main thread blocks SIGINT and SIGTERM to take them synchronously, and
//   a child would inherit that and never stop on SIGTERM);
// - the parent's environment, with `env` set on top.
// A ChildProcess still running when it is destroyed is killed (SIGKILL) and reaped: no child
// outlives its owner, even when a test fails half-way.
class ChildProcess {
 public:
  struct Options {
    std::vector<std::string> args;           // argv[1..]
    std::map<std::string, std::string> env;  // set on top of (replacing) the parent's variables
    std::filesystem::path out;               // stdout, and stderr unless `err` is set; empty: the parent's
    std::filesystem::path err;               // stderr into its own file
    bool append = false;                     // append to out/err instead of truncating them
  };

  // Starts exe. Throws std::system_error "cannot start EXE: REASON" when it cannot (no such
  // file, not executable, a log file that cannot be opened): a constructor cannot return a
  // Result, and a ChildProcess that exists owns a live child. Programs use start() below.
  ChildProcess(const std::filesystem::path& exe, const Options& options);
  // The same as a Result: the started child, or an io Error "cannot start EXE: REASON".
  static Result<std::unique_ptr<ChildProcess>> start(const std::filesystem::path& exe, const Options& options);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // The exit status once it has exited: its code, or 128 + the signal that ended it.
  std::optional<int> status();
  // Waits up to timeout for it to exit: its status, or nullopt while it still runs.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  // Waits for it to exit, however long that takes: its status.
  int wait();
  // Sends sig while it runs (never to a reaped pid, which may belong to someone else by then).
  void signal(int sig);
  // SIGTERM; SIGKILL when it has not exited within grace. Its status (nullopt only if even
  // SIGKILL did not end it within 5 s); killed() says whether SIGKILL was needed.
  std::optional<int> stop(std::chrono::milliseconds grace);
  bool killed() const { return killed_; }

 private:
  void poll();

  pid_t pid_ = -1;
  std::optional<int> status_;
  bool killed_ = false;
};

}  // namespace hexnav
