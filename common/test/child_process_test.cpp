// ChildProcess over /bin/sh: what a child gets (stdin, files, environment, signal state) and
// what its owner can do with it (wait with a deadline, signal, stop, reap).
#include <catch2/catch.hpp>

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <unistd.h>

#include "hexnav/common/child_process.hpp"

namespace fs = std::filesystem;
using hexnav::ChildProcess;
using hexnav::ErrorKind;
using namespace std::chrono_literals;

namespace {

const fs::path kSh = "/bin/sh";

struct Dir {
  Dir() {
    std::string t = (fs::temp_directory_path() / "hexnav-child-XXXXXX").string();
    REQUIRE(::mkdtemp(t.data()) != nullptr);
    path = t;
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

std::string text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ChildProcess::Options sh(const std::string& script, const fs::path& out = {}) {
  ChildProcess::Options o;
  o.args = {"-c", script};
  o.out = out;
  return o;
}

// Waits (with a deadline) until the file holds `what`: the child has got that far.
bool wait_for_text(const fs::path& p, const std::string& what, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (text(p).find(what) == std::string::npos) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

}  // namespace

TEST_CASE("a child reads /dev/null and writes stdout and stderr into its log", "[child_process]") {
  Dir d;
  ChildProcess c(kSh, sh("readlink /proc/self/fd/0; echo out; echo err >&2; exit 3", d.path / "log"));
  CHECK(c.wait() == 3);
  CHECK(text(d.path / "log") == "/dev/null\nout\nerr\n");
  CHECK(c.status() == 3);
  CHECK_FALSE(c.running());
}

TEST_CASE("stderr goes to its own file when asked, and logs are truncated or appended to", "[child_process]") {
  Dir d;
  {
    std::ofstream(d.path / "out") << "old\n";
    auto o = sh("echo out; echo err >&2", d.path / "out");
    o.err = d.path / "err";
    ChildProcess c(kSh, o);
    CHECK(c.wait() == 0);
  }
  CHECK(text(d.path / "out") == "out\n");
  CHECK(text(d.path / "err") == "err\n");
  auto again = sh("echo more", d.path / "out");
  again.append = true;
  ChildProcess c(kSh, again);
  CHECK(c.wait() == 0);
  CHECK(text(d.path / "out") == "out\nmore\n");
}

TEST_CASE("a child gets the parent's environment with the given variables on top", "[child_process]") {
  Dir d;
  REQUIRE(::setenv("HEXNAV_CHILD_KEPT", "parent", 1) == 0);
  REQUIRE(::setenv("HEXNAV_CHILD_REPLACED", "parent", 1) == 0);
  auto o = sh(R"(echo "$HEXNAV_CHILD_KEPT $HEXNAV_CHILD_REPLACED $HEXNAV_CHILD_NEW")", d.path / "log");
  o.env = {{"HEXNAV_CHILD_REPLACED", "child"}, {"HEXNAV_CHILD_NEW", "new value"}};
  ChildProcess c(kSh, o);
  CHECK(c.wait() == 0);
  CHECK(text(d.path / "log") == "parent child new value\n");
  ::unsetenv("HEXNAV_CHILD_KEPT");
  ::unsetenv("HEXNAV_CHILD_REPLACED");
}

TEST_CASE("a child starts with no signal blocked or ignored whatever the parent blocks", "[child_process]") {
  // As a service's main thread does (StopSignals): SIGTERM blocked, SIGINT ignored.
  Dir d;
  sigset_t term, old;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  REQUIRE(pthread_sigmask(SIG_BLOCK, &term, &old) == 0);
  struct sigaction ign {}, old_int {};
  ign.sa_handler = SIG_IGN;
  REQUIRE(sigaction(SIGINT, &ign, &old_int) == 0);
  std::optional<int> st;
  {
    ChildProcess c(kSh, sh("exec grep -E '^Sig(Blk|Ign)' /proc/self/status", d.path / "log"));
    st = c.wait();
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  sigaction(SIGINT, &old_int, nullptr);
  CHECK(st == 0);
  const std::string s = text(d.path / "log");
  INFO(s);
  CHECK_THAT(s, Catch::Contains("SigBlk:\t0000000000000000"));
  // SigIgn is a hex mask, bit (n - 1) for signal n: SIGINT (2) and SIGTERM (15) not ignored.
  const auto ign_at = s.find("SigIgn:\t");
  REQUIRE(ign_at != std::string::npos);
  const unsigned long long ignored = std::stoull(s.substr(ign_at + 8, 16), nullptr, 16);
  CHECK((ignored & (1ULL << (SIGINT - 1))) == 0);
  CHECK((ignored & (1ULL << (SIGTERM - 1))) == 0);
}

TEST_CASE("wait_exit gives up at its deadline on a running child, and a signal ends it", "[child_process]") {
  ChildProcess c(kSh, sh("exec sleep 30"));
  CHECK(c.wait_exit(50ms) == std::nullopt);
  CHECK(c.running());
  c.signal(SIGTERM);
  CHECK(c.wait_exit(10s) == 128 + SIGTERM);
  CHECK_FALSE(c.running());
  c.signal(SIGKILL);  // a reaped child is never signalled again
  CHECK(c.status() == 128 + SIGTERM);
}

TEST_CASE("stop ends a child with SIGTERM, or with SIGKILL when it ignores SIGTERM", "[child_process]") {
  Dir d;
  ChildProcess polite(kSh, sh("exec sleep 30"));
  CHECK(polite.stop(10s) == 128 + SIGTERM);
  CHECK_FALSE(polite.killed());

  // It says "ready" once SIGTERM is ignored, so the signal cannot arrive before the trap.
  ChildProcess stubborn(kSh, sh("trap '' TERM; echo ready; exec sleep 30", d.path / "log"));
  REQUIRE(wait_for_text(d.path / "log", "ready", 10s));
  CHECK(stubborn.stop(100ms) == 128 + SIGKILL);
  CHECK(stubborn.killed());
}

TEST_CASE("a child still running when its owner goes is killed and reaped", "[child_process]") {
  pid_t pid = -1;
  {
    ChildProcess c(kSh, sh("exec sleep 30"));
    pid = c.pid();
    REQUIRE(pid > 0);
    REQUIRE(::kill(pid, 0) == 0);
  }
  // Reaped, not a zombie: the pid no longer exists.
  CHECK(::kill(pid, 0) == -1);
  CHECK(errno == ESRCH);
}

TEST_CASE("a child that cannot start is an error naming the program or the log and why", "[child_process]") {
  Dir d;
  CHECK_THROWS_WITH(ChildProcess(d.path / "no-such-program", {}),
                    Catch::Contains("cannot start " + (d.path / "no-such-program").string()) &&
                        Catch::Contains("No such file or directory"));
  CHECK_THROWS_AS(ChildProcess(d.path / "no-such-program", {}), std::system_error);
  CHECK_THROWS_WITH(ChildProcess(kSh, sh("true", d.path / "missing-dir" / "log")),
                    Catch::Contains((d.path / "missing-dir" / "log").string()) && Catch::Contains("No such file or directory"));
  // start(): the same failures as an io Error with the same message, no exception.
  const auto missing = ChildProcess::start(d.path / "no-such-program", {});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind == ErrorKind::io);
  CHECK_THAT(missing.error().to_string(), Catch::Contains("cannot start " + (d.path / "no-such-program").string()) &&
                                              Catch::Contains("No such file or directory"));
  const auto no_log = ChildProcess::start(kSh, sh("true", d.path / "missing-dir" / "log"));
  REQUIRE_FALSE(no_log.ok());
  CHECK_THAT(no_log.error().to_string(), Catch::Contains((d.path / "missing-dir" / "log").string()));
  auto ok = ChildProcess::start(kSh, sh("exit 3", d.path / "log"));
  REQUIRE(ok.ok());
  CHECK((*ok)->wait() == 3);
}
