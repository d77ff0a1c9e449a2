// The named readings of the paper's ICACO and the CACO baselines (docs/model.md "Readings"):
// each option changes the behaviour it names.
#include <catch2/catch.hpp>

#include <string>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "plan_checks.hpp"
#include "test_worlds.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

std::unique_ptr<World> open_world(int n) {
  Map map(Grid(Layout::hex, n, n, 1000.0));
  return std::make_unique<World>(std::move(map), std::vector<ThreatZone>{}, CostWeights{}, Cell{0, 0},
                                 Cell{n - 1, n - 1});
}

struct Totals {
  long long turns = 0;
  long long failed = 0;
  long long walks = 0;
  double first_iteration_cost = 0.0;
  int with_path = 0;
};

template <typename Planner>
Totals run(const Planner& p, const World& w, int seeds) {
  Totals t;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Plan plan = p.plan(w.problem(), {}, static_cast<std::uint64_t>(seed));
    t.failed += plan.failed_walks;
    t.walks += plan.walks;
    if (plan.cells.empty()) continue;
    check_plan_is_honest(w, plan);
    ++t.with_path;
    t.turns += path_metrics(w.map, w.model, plan.cells).turns;
    t.first_iteration_cost += plan.convergence.front();
  }
  return t;
}

}  // namespace

TEST_CASE("ICACO readings: names, each Table 2 with only the fields it names changed", "[icaco][readings]") {
  const IcacoConfig paper = IcacoConfig::paper();
  REQUIRE(icaco_reading("paper"));
  CHECK(icaco_reading("paper")->goal_distance_power == 3.0);
  CHECK_FALSE(icaco_reading("paper")->turn_angle_in_degrees);
  CHECK(icaco_reading("paper")->backtrack);
  CHECK(icaco_reading("paper")->centre_line_sigma_per_distance == 0.0);
  CHECK_FALSE(icaco_reading("no-such-reading"));
  CHECK(icaco_reading("paper-sigma")->centre_line_sigma_per_distance == 0.25);
  CHECK(icaco_reading("paper-degrees")->turn_angle_in_degrees);
  CHECK(icaco_reading("paper-d1")->goal_distance_power == 1.0);
  CHECK_FALSE(icaco_reading("paper-die")->backtrack);
  const IcacoConfig all = *icaco_reading("paper-sigma-d1-degrees");
  CHECK(all.centre_line_sigma_per_distance == 0.25);
  CHECK(all.turn_angle_in_degrees);
  CHECK(all.goal_distance_power == 1.0);
  for (const IcacoReading& r : icaco_readings()) {
    INFO(r.name);
    CHECK(r.config.validate().ok());
    CHECK_FALSE(r.reads.empty());
    // Table 2 and no extension in every reading.
    CHECK(r.config.alpha == paper.alpha);
    CHECK(r.config.ants == 0);
    CHECK(r.config.local_search_depth == 0);
    CHECK_FALSE(r.config.mmas_bounds);
    CHECK(r.config.move_cost_exponent == 0.0);
  }
  // The defaults keep today's behaviour.
  const IcacoConfig d = IcacoConfig::defaults();
  CHECK(d.goal_distance_power == 3.0);
  CHECK_FALSE(d.turn_angle_in_degrees);
  CHECK(d.backtrack);
  IcacoConfig bad = paper;
  bad.goal_distance_power = -1.0;
  CHECK_THAT(error_text(bad.validate()), Catch::StartsWith("goal_distance_power"));
}

TEST_CASE("ICACO paper-degrees: theta in degrees makes the turn term count, so fewer turns", "[icaco][readings]") {
  // Open 24 x 24 map, the goal off every lattice line: radians make psi * theta a rounding
  // error beside d^3; degrees (psi * 60 per turn) make each turn cost like a step closer.
  const auto w = open_world(24);
  const Totals rad = run(Icaco(*icaco_reading("paper")), *w, 4);
  const Totals deg = run(Icaco(*icaco_reading("paper-degrees")), *w, 4);
  REQUIRE(rad.with_path == 4);
  REQUIRE(deg.with_path == 4);
  INFO("turns radians " << rad.turns << ", degrees " << deg.turns);
  CHECK(deg.turns < rad.turns);
}

TEST_CASE("ICACO paper-d1: d instead of d^3 weakens the pull to the goal", "[icaco][readings]") {
  const auto w = open_world(24);
  const Totals d3 = run(Icaco(*icaco_reading("paper")), *w, 4);
  const Totals d1 = run(Icaco(*icaco_reading("paper-d1")), *w, 4);
  REQUIRE(d3.with_path == 4);
  REQUIRE(d1.with_path == 4);
  INFO("first-iteration cost d^3 " << d3.first_iteration_cost << ", d " << d1.first_iteration_cost);
  CHECK(d1.first_iteration_cost > d3.first_iteration_cost);
}

TEST_CASE("No backtracking: ants in a dead end die, with backtracking none fails", "[icaco][caco][readings]") {
  const auto w = u_trap_world(20);
  const Totals back = run(Icaco(*icaco_reading("paper")), *w, 2);
  const Totals die = run(Icaco(*icaco_reading("paper-die")), *w, 2);
  CHECK(back.failed == 0);  // uncapped walks with backtracking always arrive on a connected map
  CHECK(die.failed > 0);
  CHECK(die.walks == back.walks);

  const Totals caco_back = run(Caco(*caco_reading("caco-paper")), *w, 2);
  const Totals caco_die = run(Caco(*caco_reading("caco-paper-die")), *w, 2);
  CHECK(caco_back.failed == 0);
  CHECK(caco_die.failed > 0);
}

TEST_CASE("CACO readings: caco is today's baseline, caco-paper is eq. 7 and Table 1", "[caco][readings]") {
  const CacoConfig ours = *caco_reading("caco");
  CHECK(ours.ants == 50);
  CHECK(ours.eta_to_goal);
  CHECK(ours.backtrack);
  const CacoConfig t1 = *caco_reading("caco-paper");
  CHECK(t1.ants == 55);
  CHECK_FALSE(t1.eta_to_goal);
  CHECK(t1.backtrack);
  CHECK_FALSE(caco_reading("caco-die")->backtrack);
  CHECK(caco_reading("caco-die")->eta_to_goal);
  CHECK_FALSE(caco_reading("caco-paper-die")->backtrack);
  CHECK_FALSE(caco_reading("nope"));
  for (const CacoReading& r : caco_readings()) {
    INFO(r.name);
    CHECK(r.config.validate().ok());
  }
}

TEST_CASE("CACO eta between cells guides nothing on a hex grid: first walks wander", "[caco][readings]") {
  const auto w = open_world(16);
  CacoConfig to_goal = CacoConfig::paper();
  CacoConfig between = to_goal;
  between.eta_to_goal = false;
  const Totals g = run(Caco(to_goal), *w, 3);
  const Totals b = run(Caco(between), *w, 3);
  REQUIRE(g.with_path == 3);
  REQUIRE(b.with_path == 3);
  INFO("first-iteration cost to goal " << g.first_iteration_cost << ", between cells " << b.first_iteration_cost);
  CHECK(b.first_iteration_cost > 1.5 * g.first_iteration_cost);
}
