// hexnav-sim --progress: the distance left along the plan and the line's text (progress.hpp).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "hexnav/hil/progress.hpp"

using hexnav::Vec2;
using hexnav::hil::progress_text;
using hexnav::hil::remaining_along;

TEST_CASE("remaining_along measures from the vehicle along the rest of the plan", "[progress]") {
  // An L: 100 m east, then 50 m north.
  const std::vector<Vec2> path{{0, 0}, {100, 0}, {100, 50}};
  CHECK(remaining_along(path, {0, 0}) == Approx(150));
  CHECK(remaining_along(path, {40, 0}) == Approx(110));
  // Beside the first leg (avoiding): to that leg's end, then the rest.
  CHECK(remaining_along(path, {40, 10}) == Approx(std::hypot(60.0, 10.0) + 50));
  // On the second leg.
  CHECK(remaining_along(path, {100, 20}) == Approx(30));
  CHECK(remaining_along(path, {100, 50}) == Approx(0).margin(1e-9));
  // At the corner both legs are nearest: the later one counts (the vehicle is past the first).
  CHECK(remaining_along(path, {100, 0}) == Approx(50));
}

TEST_CASE("remaining_along on degenerate plans", "[progress]") {
  CHECK(remaining_along({}, {3, 4}) == 0.0);
  CHECK(remaining_along({{0, 0}}, {3, 4}) == Approx(5));
  // Repeated points (zero-length segments) do not divide by zero.
  CHECK(remaining_along({{0, 0}, {0, 0}, {10, 0}}, {5, 0}) == Approx(5));
}

TEST_CASE("progress_text shows simulated time, distance left and the wall-clock ETA", "[progress]") {
  // 1000 m route, 400 m flown in 20 wall s (20 m/s): 600 m left is 30 s; 60 s simulated, 3x.
  const std::string line = progress_text(60.0, 600.0, 1000.0, 20.0);
  CHECK(line.find("t 60.0 s simulated (3.0x)") != std::string::npos);
  CHECK(line.find("600 m to the goal (40% flown)") != std::string::npos);
  CHECK(line.find("ETA 0:30") != std::string::npos);
  // Long ETAs get hours.
  CHECK(progress_text(10.0, 9000.0, 9010.0, 10.0).find("ETA 2:30:00") != std::string::npos);
  // Nothing flown yet (or the route grew with a replan): no ETA, percentage clamped at 0.
  const std::string start = progress_text(0.0, 1000.0, 1000.0, 0.0);
  CHECK(start.find("ETA --") != std::string::npos);
  CHECK(start.find("(0% flown)") != std::string::npos);
  CHECK(progress_text(5.0, 1200.0, 1000.0, 2.0).find("ETA --") != std::string::npos);
}

TEST_CASE("ProgressLine draws nothing when stderr is not a terminal or it is off", "[progress]") {
  // ctest's stderr is a pipe or a file: enabled(true) still gives a disabled line.
  hexnav::hil::ProgressLine off(false);
  CHECK_FALSE(off.enabled());
  CHECK_FALSE(off.due());
  hexnav::hil::ProgressLine piped(true);
  if (::isatty(2) == 0) CHECK_FALSE(piped.enabled());
}
