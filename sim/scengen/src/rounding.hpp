#pragma once

#include <cmath>
#include <cstdlib>

// Rounding shared by the generator and the pop-up placement (internal to hexnav_scengen).
namespace hexnav::scengen::detail {

// Values are rounded before they are written so the YAML reads well (1234 m, not
// 1234.0000000002 m); rounding to a whole number of steps then dividing by a power of ten gives
// the double nearest the short decimal, which to_yaml prints exactly.
inline double round_to_decimals(double x, int decimals) {
  double scale = 1.0;
  for (int i = 0; i < std::abs(decimals); ++i) scale *= 10.0;
  return decimals >= 0 ? std::round(x * scale) / scale : std::round(x / scale) * scale;
}

// Decimals that keep about a thousandth of a cell spacing: 0 for 1000 m, 1 for 577 m.
inline int length_decimals(double spacing_m) {
  int decimals = 3;
  double p = 1.0;
  while (p * 10.0 <= spacing_m) {
    p *= 10.0;
    --decimals;
  }
  while (p > spacing_m) {
    p /= 10.0;
    ++decimals;
  }
  return decimals;
}

}  // namespace hexnav::scengen::detail
