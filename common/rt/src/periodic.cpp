#include "hexnav/rt/periodic.hpp"

#include <cassert>

#include "hexnav/rt/realtime.hpp"

namespace hexnav::rt {

PeriodicDeadline::PeriodicDeadline(std::int64_t period_ns, OverrunPolicy policy) noexcept
    : period_ns_(period_ns), policy_(policy) {
  assert(period_ns > 0);
}

void PeriodicDeadline::start(std::int64_t now_ns) noexcept {
  next_ns_ = now_ns;
  index_ = 0;
  overruns_ = 0;
  skipped_ = 0;
}

Release PeriodicDeadline::wait() noexcept {
  sleep_until_ns(next_ns_);
  Release r;
  r.index = index_;
  r.deadline_ns = next_ns_;
  r.wake_ns = monotonic_ns();
  next_ns_ += period_ns_;
  ++index_;
  return r;
}

bool PeriodicDeadline::finish(std::int64_t end_ns) noexcept {
  if (end_ns <= next_ns_) return false;
  ++overruns_;
  if (policy_ == OverrunPolicy::catch_up) return true;
  // Skip the releases already missed rather than running late cycles back to back.
  const std::int64_t missed = (end_ns - next_ns_) / period_ns_ + 1;
  skipped_ += static_cast<std::uint64_t>(missed);
  index_ += static_cast<std::uint64_t>(missed);
  next_ns_ += missed * period_ns_;
  return true;
}

void PeriodicDeadline::set_period(std::int64_t period_ns) noexcept {
  assert(period_ns > 0);
  next_ns_ += period_ns - period_ns_;
  period_ns_ = period_ns;
}

}  // namespace hexnav::rt
