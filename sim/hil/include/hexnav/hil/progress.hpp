#pragma once

// hexnav-sim --progress (docs/hil-sim.md#command-line): one self-overwriting line on stderr while
// the mission flies, when stderr is a terminal: simulated time, distance left along the plan and
// the wall-clock ETA. `hexnav mission` asks for it when its own stderr is a terminal; logs, pipes
// and the tests that compare outputs never see it.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/vec2.hpp"

namespace hexnav::hil {

// Metres left from p to the end of the polyline `path` (the plan's key nodes): from p to the end
// of the segment nearest p, then along the rest. 0 for an empty path; |p - path[0]| for one point.
double remaining_along(const std::vector<Vec2>& path, Vec2 p);

// The line for: t_s simulated seconds flown, remaining_m of route_m left, wall_s wall seconds
// since take-off. The ETA extrapolates the wall rate at which the route got shorter so far
// (holds and replans included); "ETA --" until a metre of it is done.
std::string progress_text(double t_s, double remaining_m, double route_m, double wall_s);

// The terminal line: update() at most 10 times a wall second, clear() before anything else is
// printed (log lines, the summary). Disabled (does nothing) unless enabled and stderr is a TTY.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  ~ProgressLine() { clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  // Whether an update now would draw (throttle); cheap, so callers compute the text only then.
  bool due() const;
  void update(const std::string& text);
  void clear();

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace hexnav::hil
