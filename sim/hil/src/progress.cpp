#include "hexnav/hil/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hexnav::hil {

double remaining_along(const std::vector<Vec2>& path, Vec2 p) {
  if (path.empty()) return 0.0;
  if (path.size() == 1) return (p - path[0]).norm();
  // The segment nearest p (the later one on a tie: the vehicle moves forward), then from p to
  // its end and along the segments after it.
  std::size_t best = 1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec2 a = path[i - 1], b = path[i], ab = b - a;
    const double len2 = ab.dot(ab);
    const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (p - (a + ab * u)).norm();
    if (d <= best_d) {
      best_d = d;
      best = i;
    }
  }
  double rest = (path[best] - p).norm();
  for (std::size_t i = best + 1; i < path.size(); ++i) rest += (path[i] - path[i - 1]).norm();
  return rest;
}

namespace {
std::string clock_text(double s) {
  const long v = std::lround(std::max(0.0, s));
  char buf[32];
  if (v >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", v / 3600, v / 60 % 60, v % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", v / 60, v % 60);
  return buf;
}
}  // namespace

std::string progress_text(double t_s, double remaining_m, double route_m, double wall_s) {
  const double done_m = route_m - remaining_m;
  const double pct = route_m > 0 ? std::clamp(100.0 * done_m / route_m, 0.0, 100.0) : 0.0;
  char buf[160];
  std::string eta = "ETA --";
  if (done_m >= 1.0 && wall_s > 0) eta = "ETA " + clock_text(remaining_m / (done_m / wall_s));
  const double rate = wall_s > 0 ? t_s / wall_s : 0.0;
  std::snprintf(buf, sizeof buf, "hexnav-sim: t %.1f s simulated (%.1fx), %.0f m to the goal (%.0f%% flown), %s", t_s, rate,
                std::max(0.0, remaining_m), pct, eta.c_str());
  return buf;
}

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {}

bool ProgressLine::due() const {
  return enabled_ && (!shown_ || std::chrono::steady_clock::now() - last_ >= std::chrono::milliseconds(100));
}

void ProgressLine::update(const std::string& text) {
  if (!enabled_) return;
  last_ = std::chrono::steady_clock::now();
  shown_ = true;
  // \r + erase to the end of the line: one line that rewrites itself.
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::clear() {
  if (!enabled_ || !shown_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace hexnav::hil
