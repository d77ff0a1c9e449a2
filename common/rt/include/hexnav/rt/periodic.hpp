#pragma once

// A periodic release on CLOCK_MONOTONIC absolute deadlines for every loop of hexnav (the
// executive's real-time loop, the simulator's real-time clock): release k is due at
// start + k * period, so the loop does not drift with its work time (unlike a relative sleep
// after each cycle). A cycle whose work runs past the next release is an overrun, counted; what
// happens to the releases it missed is the loop's policy:
//   skip      they are skipped (counted) and the loop resumes on the grid: a controller acts on
//             fresh data rather than running stale cycles back to back (the executive);
//   catch_up  they run at once, back to back, until the loop is on time again: a simulated world
//             whose clock must keep pace with the wall (the simulator's vehicle).
//
// Used from one thread. wait() sleeps (clock_nanosleep, TIMER_ABSTIME); nothing allocates.

#include <cstdint>

namespace hexnav::rt {

struct Release {
  std::uint64_t index = 0;      // releases since start(), skipped ones included
  std::int64_t deadline_ns = 0; // when it was due (CLOCK_MONOTONIC)
  std::int64_t wake_ns = 0;     // when the thread woke for it
  std::int64_t jitter_ns() const noexcept { return wake_ns - deadline_ns; }
};

enum class OverrunPolicy : std::uint8_t { skip, catch_up };

class PeriodicDeadline {
 public:
  // period_ns > 0 (asserted).
  explicit PeriodicDeadline(std::int64_t period_ns, OverrunPolicy policy = OverrunPolicy::skip) noexcept;

  // The first release is due at now_ns (CLOCK_MONOTONIC): the first wait() returns at once.
  void start(std::int64_t now_ns) noexcept;
  // Sleeps until the next release is due (returns at once when it is already due).
  Release wait() noexcept;
  // The end of the cycle that began at the last wait(): counts an overrun when end_ns is past the
  // next release and (policy skip) moves that release past end_ns, skipping the missed ones.
  // Returns true on an overrun.
  bool finish(std::int64_t end_ns) noexcept;
  // A new period from the next release on (> 0, asserted).
  void set_period(std::int64_t period_ns) noexcept;

  std::int64_t period_ns() const noexcept { return period_ns_; }
  std::int64_t next_deadline_ns() const noexcept { return next_ns_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t skipped() const noexcept { return skipped_; }

 private:
  std::int64_t period_ns_;
  OverrunPolicy policy_;
  std::int64_t next_ns_ = 0;
  std::uint64_t index_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace hexnav::rt
