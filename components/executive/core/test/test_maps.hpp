#pragma once

#include <string>
#include <vector>

#include "hexnav/common/map.hpp"

namespace hexnav::test {

// A hex map from a picture: first line = top row, '#' obstacle, anything else free.
inline Map map_from_picture(const std::vector<std::string>& rows, double spacing_m = 1000.0) {
  const int nr = static_cast<int>(rows.size());
  const int nc = static_cast<int>(rows.front().size());
  Map m(Grid(Layout::hex, nr, nc, spacing_m));
  for (int i = 0; i < nr; ++i) {
    for (int c = 0; c < nc; ++c) {
      if (rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] == '#') m.set_obstacle({nr - 1 - i, c});
    }
  }
  return m;
}

}  // namespace hexnav::test
