#include "hexnav/rt/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace hexnav::rt {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

namespace {
std::string errno_name(int e) {
  switch (e) {
    case EPERM: return "EPERM";
    case EINVAL: return "EINVAL";
    case ENOMEM: return "ENOMEM";
    case EAGAIN: return "EAGAIN";
    default: return "errno " + std::to_string(e);
  }
}
}  // namespace

PrivilegeResult request_fifo(int priority) {
  PrivilegeResult r;
  const std::string what = "SCHED_FIFO " + std::to_string(priority);
  if (priority <= 0) {
    r.detail = "SCHED_FIFO: not requested (--rt-priority 0), the loop runs SCHED_OTHER";
    return r;
  }
  r.requested = true;
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc == 0) {
    r.granted = true;
    r.detail = what + ": granted";
    return r;
  }
  r.error = rc;
  std::string why = errno_name(rc) + ": " + std::strerror(rc);
  if (rc == EPERM) {
    rlimit lim{};
    getrlimit(RLIMIT_RTPRIO, &lim);
    why += "; needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " + std::to_string(priority) + " (now " +
           (lim.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(lim.rlim_cur)) + ")";
  } else if (rc == EINVAL) {
    why += "; priorities are " + std::to_string(sched_get_priority_min(SCHED_FIFO)) + ".." +
           std::to_string(sched_get_priority_max(SCHED_FIFO));
  }
  r.detail = what + ": NOT granted (" + why + "), the loop runs SCHED_OTHER";
  return r;
}

PrivilegeResult request_memory_lock(bool requested) {
  PrivilegeResult r;
  if (!requested) {
    r.detail = "mlockall: not requested (--no-mlock)";
    return r;
  }
  r.requested = true;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.granted = true;
    r.detail = "mlockall: granted";
    return r;
  }
  r.error = errno;
  std::string why = errno_name(r.error) + ": " + std::strerror(r.error);
  if (r.error == EPERM || r.error == ENOMEM) {
    rlimit lim{};
    getrlimit(RLIMIT_MEMLOCK, &lim);
    why += "; needs CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK (now " +
           (lim.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(lim.rlim_cur / 1024) + " KiB") + ")";
  }
  r.detail = "mlockall: NOT granted (" + why + "), pages may fault in the loop";
  return r;
}

void prefault_stack(std::size_t bytes) noexcept {
  // A volatile buffer on this frame: the compiler may not drop the writes.
  constexpr std::size_t kMax = 256 * 1024;
  volatile unsigned char buf[kMax];
  const std::size_t n = bytes < kMax ? bytes : kMax;
  for (std::size_t i = 0; i < n; i += 4096) buf[i] = 0;
  // Read one back: the writes are observable, not "set but not used".
  if (n > 0) buf[n - 1] = buf[0];
}

}  // namespace hexnav::rt
