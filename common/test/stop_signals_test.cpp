#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "hexnav/common/stop_signals.hpp"

namespace {

// The scheduler state of one of this process's threads (/proc/self/task/TID/stat, field 3):
// 'S' while it sleeps in a system call such as sigtimedwait.
char thread_state(pid_t tid) {
  std::ifstream in("/proc/self/task/" + std::to_string(tid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const auto paren = stat.rfind(')');  // the name, in parentheses, may itself hold spaces
  return paren != std::string::npos && paren + 2 < stat.size() ? stat[paren + 2] : '?';
}

}  // namespace

TEST_CASE("StopSignals takes SIGINT and SIGTERM synchronously and times out without them", "[stop_signals]") {
  const hexnav::StopSignals stop;  // blocks them in this (the only) thread
  CHECK(stop.wait(0.05) == 0);
  REQUIRE(raise(SIGTERM) == 0);  // pending, not delivered: the process goes on
  CHECK(stop.wait(1.0) == SIGTERM);
  REQUIRE(raise(SIGINT) == 0);
  CHECK(stop.wait(-1.0) == SIGINT);
  CHECK(std::string(hexnav::StopSignals::name(SIGINT)) == "SIGINT");
  CHECK(std::string(hexnav::StopSignals::name(0)) == "no signal");
}

TEST_CASE("StopSignals wait blocks until a signal comes, not returning early", "[stop_signals]") {
  const hexnav::StopSignals stop;
  const pid_t main_tid = static_cast<pid_t>(::syscall(SYS_gettid));
  std::atomic<bool> about_to_wait{false};
  std::atomic<bool> saw_it_asleep{false};
  // Another thread (it inherits the blocked mask) sends SIGTERM to the process once this thread
  // is asleep in wait(): a wait that returned at once, or polled, would give 0 instead.
  std::thread sender([&] {
    while (!about_to_wait.load()) std::this_thread::yield();
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (thread_state(main_tid) != 'S' && std::chrono::steady_clock::now() < end) std::this_thread::yield();
    saw_it_asleep = thread_state(main_tid) == 'S';
    ::kill(::getpid(), SIGTERM);
  });
  about_to_wait = true;
  const int got = stop.wait(30.0);
  sender.join();
  CHECK(saw_it_asleep);
  CHECK(got == SIGTERM);
}
