#pragma once

// Real-time plumbing of the services' loops (executive, simulator): the monotonic clock,
// absolute-deadline sleeps, and the privileges a flight computer grants (SCHED_FIFO, locked memory). The privilege calls
// say whether they were granted and, if not, why, for the start-up banner and ExecutiveStatus.

#include <cstddef>
#include <cstdint>
#include <string>

namespace hexnav::rt {

// CLOCK_MONOTONIC in nanoseconds.
std::int64_t monotonic_ns() noexcept;
// Sleeps until CLOCK_MONOTONIC reaches t_ns (clock_nanosleep, TIMER_ABSTIME; resumes after
// signals). Returns at once when t_ns has passed.
void sleep_until_ns(std::int64_t t_ns) noexcept;

struct PrivilegeResult {
  bool requested = false;
  bool granted = false;
  int error = 0;       // errno when refused
  std::string detail;  // "SCHED_FIFO 50: granted", "...: not granted (EPERM: ...)"
};

// SCHED_FIFO at `priority` (1..99) for the calling thread. priority 0: not requested.
PrivilegeResult request_fifo(int priority);
// mlockall(MCL_CURRENT | MCL_FUTURE) for the process. requested false: not asked for.
PrivilegeResult request_memory_lock(bool requested);
// Touches `bytes` of the calling thread's stack, so that with locked memory the loop never
// takes a page fault on it.
void prefault_stack(std::size_t bytes) noexcept;

}  // namespace hexnav::rt
