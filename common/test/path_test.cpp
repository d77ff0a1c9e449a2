#include "hexnav/common/path.hpp"

#include <catch2/catch.hpp>

using namespace hexnav;

TEST_CASE("validate_path names the first problem", "[path]") {
  Map map(Grid(Layout::hex, 5, 5, 1000.0));
  map.set_obstacle({1, 2});
  const Cell s{0, 0}, g{0, 3};
  auto err = [&](std::vector<Cell> p) {
    auto r = validate_path(map, p, s, g);
    REQUIRE_FALSE(r.ok());
    return r.error().to_string();
  };
  CHECK(validate_path(map, std::vector<Cell>{{0, 0}, {0, 1}, {0, 2}, {0, 3}}, s, g).ok());
  CHECK(err({}) == "path: is empty");
  CHECK_THAT(err({{0, 1}, {0, 2}, {0, 3}}), Catch::StartsWith("path[0]: [0, 1] is not the start"));
  CHECK_THAT(err({{0, 0}, {0, 1}, {0, 2}}), Catch::StartsWith("path[2]: [0, 2] is not the goal"));
  CHECK_THAT(err({{0, 0}, {0, 2}, {0, 3}}), Catch::Contains("path[1]: [0, 2] is not adjacent to [0, 0]"));
  CHECK_THAT(err({{0, 0}, {0, 1}, {1, 2}, {0, 3}}), Catch::Contains("path[2]: [1, 2] is off the grid or an obstacle"));
  CHECK_THAT(err({{0, 0}, {0, 1}, {0, 0}, {0, 1}, {0, 3}}), Catch::Contains("visited twice"));
}

TEST_CASE("square8 paths may not cut corners", "[path]") {
  Map map(Grid(Layout::square8, 3, 3, 1000.0));
  map.set_obstacle({0, 1});
  auto r = validate_path(map, std::vector<Cell>{{0, 0}, {1, 1}}, {0, 0}, {1, 1});
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().what, Catch::Contains("corner"));
}

TEST_CASE("turns, key nodes and metrics of a cell path", "[path]") {
  Map map(Grid(Layout::hex, 6, 6, 1000.0));
  const CostModel model({}, {});
  // E, E, NE, NE, E: two direction changes.
  const std::vector<Cell> p{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 3}, {2, 4}};
  const auto m = path_metrics(map, model, p);
  CHECK(m.turns == 2);
  CHECK(m.cost.length_km == Approx(5.0));
  CHECK(m.cost.cost == Approx(5.0));
  CHECK(m.turn_angle_rad == Approx(2 * 3.14159265358979 / 3));
  const auto k = key_nodes(map.grid(), p);
  REQUIRE(k.size() == 4);
  CHECK(k[0] == Cell{0, 0});
  CHECK(k[1] == Cell{0, 2});
  CHECK(k[2] == Cell{2, 3});
  CHECK(k[3] == Cell{2, 4});
  CHECK(key_nodes(map.grid(), std::vector<Cell>{{1, 1}}).size() == 1);
}
