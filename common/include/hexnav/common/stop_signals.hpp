#pragma once

#include <csignal>

namespace hexnav {

// SIGINT and SIGTERM, taken synchronously by a service's main thread. Construct it before any
// other thread starts (Cyclone starts its own with the domain): every thread inherits the
// blocked mask, so no thread ever runs a handler and only wait() sees the signals.
class StopSignals {
 public:
  StopSignals();
  // Waits up to timeout_s (< 0: for ever) for SIGINT or SIGTERM: the signal, or 0 on time-out.
  int wait(double timeout_s) const;
  // "SIGINT", "SIGTERM", or "no signal".
  static const char* name(int sig);
  // Once stopping: ends the process with `status` if it is still alive after timeout_s, saying
  // so on stderr as `who`. Cyclone's teardown can wait for ever when the network under it is
  // gone (an interface removed, a namespace deleted); a service that was told to stop stops.
  static void exit_watchdog(double timeout_s, const char* who, int status);

 private:
  sigset_t set_;
};

}  // namespace hexnav
