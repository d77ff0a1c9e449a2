// Planning a fleet: the earlier vehicles' timed paths known, cells shared at similar times cost
// (docs/model.md#fleets).
#include "hexnav/mission_planner/fleet.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "hexnav/common/path.hpp"

using namespace hexnav;
using namespace hexnav::planner;

namespace {

// Two corridors (rows 1 and 5) around a wall (rows 2-4, cols 3-8), open ends.
Map two_corridors() {
  Map m(Grid(Layout::hex, 7, 12, 1000.0));
  for (int r = 2; r <= 4; ++r) {
    for (int c = 3; c <= 8; ++c) m.set_obstacle({r, c});
  }
  for (int c = 3; c <= 8; ++c) {
    m.set_obstacle({0, c});
    m.set_obstacle({6, c});
  }
  return m;
}

bool uses(const std::vector<Cell>& cells, Cell c) { return std::find(cells.begin(), cells.end(), c) != cells.end(); }

}  // namespace

TEST_CASE("Timed cells and the sharing window", "[planner][fleet]") {
  const Grid g(Layout::hex, 4, 4, 1000.0);
  const std::vector<Cell> path{{0, 0}, {0, 1}, {0, 2}};
  const auto t = timed_cells(g, path, 5.0, 50.0);
  REQUIRE(t.size() == 3);
  CHECK(t[0].t_s == 5.0);
  CHECK(t[1].t_s == Approx(25.0));
  CHECK(t[2].t_s == Approx(45.0));
  FleetPlanOptions o;
  CHECK(share_window_s(g, o) == Approx((1000.0 + 300.0) / 50.0));
  // The reverse path, launched at 0: over (0, 2) at 0 s, 45 s before the first: not shared; over
  // (0, 1) at 20 s, 5 s from the first: shared; over (0, 0) at 40 s, 35 s after it: not.
  const std::vector<Cell> back{{0, 2}, {0, 1}, {0, 0}};
  const std::vector<std::vector<TimedCell>> earlier{t};
  const auto shared = shared_cells(timed_cells(g, back, 0.0, 50.0), earlier, share_window_s(g, o));
  CHECK(shared == std::vector<int>{1});
}

TEST_CASE("The second of two head-on vehicles takes the other corridor", "[planner][fleet]") {
  const Map map = two_corridors();
  const CostModel model({}, CostWeights{});
  const std::vector<FleetMember> members{{{3, 0}, {3, 11}, 0.0}, {{3, 11}, {3, 0}, 0.0}};
  // Alone, both take the same corridor (the exact planner breaks the tie the same way).
  FleetPlanOptions off;
  off.share_cost = 0.0;
  const FleetPlan alone = plan_fleet(map, model, members, off, exact_planner(), 1);
  REQUIRE(alone.plans.size() == 2);
  CHECK(alone.shared[1] > 0);
  const FleetPlan fp = plan_fleet(map, model, members, FleetPlanOptions{}, exact_planner(), 1);
  REQUIRE(fp.plans.size() == 2);
  REQUIRE_FALSE(fp.plans[0].cells.empty());
  REQUIRE_FALSE(fp.plans[1].cells.empty());
  CHECK(fp.shared[0] == 0);
  CHECK(fp.shared[1] == 0);
  CHECK(fp.rounds[1] >= 2);
  // One corridor each.
  const bool a_low = uses(fp.plans[0].cells, {1, 5});
  const bool b_low = uses(fp.plans[1].cells, {1, 5});
  CHECK(a_low != b_low);
  // The first vehicle is planned alone: the same plan as without the rule.
  CHECK(fp.plans[0].cells == alone.plans[0].cells);
  // The second's path came from a penalised round: its certificate is still against its own
  // problem's optimum on the mission's costs (what GlobalPath.cost is measured with).
  REQUIRE(alone.plans[1].optimum_cost);
  REQUIRE(fp.plans[1].optimum_cost);
  CHECK(*fp.plans[1].optimum_cost == *alone.plans[1].optimum_cost);
  REQUIRE(fp.plans[1].gap_pct());
  const double optimum = *alone.plans[1].optimum_cost;
  const double cost = path_metrics(map, model, fp.plans[1].cells).cost.cost;
  CHECK(*fp.plans[1].gap_pct() >= 0.0);
  CHECK(*fp.plans[1].gap_pct() == Approx(std::max(0.0, 100.0 * (cost - optimum) / optimum)).margin(1e-9));
}

TEST_CASE("With one way only the vehicles keep it (a cost, not a ban)", "[planner][fleet]") {
  Map map = two_corridors();
  for (int c = 3; c <= 8; ++c) map.set_obstacle({5, c});  // the upper corridor closed
  const CostModel model({}, CostWeights{});
  const std::vector<FleetMember> members{{{3, 0}, {3, 11}, 0.0}, {{3, 11}, {3, 0}, 0.0}};
  const FleetPlan fp = plan_fleet(map, model, members, FleetPlanOptions{}, exact_planner(), 1);
  REQUIRE_FALSE(fp.plans[1].cells.empty());
  CHECK(uses(fp.plans[1].cells, {1, 5}));
  CHECK(fp.shared[1] > 0);
}
