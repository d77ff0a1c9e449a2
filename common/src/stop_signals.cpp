#include "hexnav/common/stop_signals.hpp"

#include <pthread.h>

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <thread>

namespace hexnav {

StopSignals::StopSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
}

int StopSignals::wait(double timeout_s) const {
  if (timeout_s < 0) {
    for (;;) {
      const int sig = sigwaitinfo(&set_, nullptr);
      if (sig > 0) return sig;  // else EINTR: wait again
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left_s = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left_s <= 0) return 0;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left_s);
    ts.tv_nsec = static_cast<long>((left_s - static_cast<double>(ts.tv_sec)) * 1e9);
    const int sig = sigtimedwait(&set_, nullptr, &ts);
    if (sig > 0) return sig;
    if (errno == EAGAIN) return 0;
  }
}

void StopSignals::exit_watchdog(double timeout_s, const char* who, int status) {
  std::thread([timeout_s, who, status] {
    std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
    std::fprintf(stderr, "%s: shutdown did not finish within %g s (DDS teardown stuck: is the network gone?), exiting\n",
                 who, timeout_s);
    std::fflush(stderr);
    _exit(status);
  }).detach();
}

const char* StopSignals::name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "no signal";
}

}  // namespace hexnav
