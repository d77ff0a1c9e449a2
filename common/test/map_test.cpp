#include "hexnav/common/map.hpp"

#include <catch2/catch.hpp>

using namespace hexnav;

TEST_CASE("obstacles are counted and block moves", "[map]") {
  Map m(Grid(Layout::hex, 4, 4, 1000.0));
  CHECK(m.free_count() == 16);
  m.set_obstacle({1, 1});
  m.set_obstacle({1, 1});  // idempotent
  CHECK(m.free_count() == 15);
  CHECK_FALSE(m.is_free({1, 1}));
  CHECK_FALSE(m.is_free({-1, 0}));
  CHECK_FALSE(m.step({1, 0}, 0));  // east of (1,0) is (1,1)
  CHECK(m.step({1, 0}, 4) == Cell{2, 0});
  m.set_obstacle({1, 1}, false);
  CHECK(m.free_count() == 16);
  CHECK(m.step({1, 0}, 0) == Cell{1, 1});
}

TEST_CASE("square8 forbids cutting an obstacle's corner", "[map]") {
  Map m(Grid(Layout::square8, 3, 3, 1000.0));
  CHECK(m.step({0, 0}, 7) == Cell{1, 1});  // NE, both orthogonals free
  m.set_obstacle({0, 1});                 // east of (0,0)
  CHECK_FALSE(m.step({0, 0}, 7));
  CHECK(m.step({0, 0}, 6) == Cell{1, 0});
  m.set_obstacle({0, 1}, false);
  m.set_obstacle({1, 0});  // north of (0,0)
  CHECK_FALSE(m.step({0, 0}, 7));
}

TEST_CASE("reachability over free cells", "[map]") {
  Map m(Grid(Layout::hex, 5, 5, 1000.0));
  CHECK(m.reachable({0, 0}, {4, 4}));
  for (int c = 0; c < 5; ++c) m.set_obstacle({2, c});  // a full wall
  CHECK_FALSE(m.reachable({0, 0}, {4, 4}));
  CHECK(m.reachable({0, 0}, {1, 4}));
  m.set_obstacle({2, 4}, false);
  CHECK(m.reachable({0, 0}, {4, 4}));
  CHECK_FALSE(m.reachable({0, 0}, {2, 0}));  // goal on an obstacle
}
