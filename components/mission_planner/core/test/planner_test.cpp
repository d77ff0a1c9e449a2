// The one planner interface (planner.hpp): Problem + Bounds -> Plan, the CellGraph a Problem
// is built on, and a replan on a kept graph (docs/mission-planner.md#the-planner-interface).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/replan.hpp"
#include "test_worlds.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

// Every edge cost and the lowest one equal, bit for bit (same doubles, not within a tolerance).
void check_same_costs(const EdgeCosts& a, const EdgeCosts& b) {
  REQUIRE(a.cell_count() == b.cell_count());
  REQUIRE(a.direction_count() == b.direction_count());
  int differ = 0;
  for (int i = 0; i < a.cell_count(); ++i) {
    for (int d = 0; d < a.direction_count(); ++d) {
      const double x = a.edge(i, d), y = b.edge(i, d);
      if (!(x == y || (std::isinf(x) && std::isinf(y)))) ++differ;
    }
  }
  CHECK(differ == 0);
  CHECK(a.min_edge() == b.min_edge());
}

// The same replan answer: path, key nodes, the way out of a pocket and what flies.
void check_same_answer(const ReplanAnswer& a, const ReplanAnswer& b) {
  CHECK(a.from == b.from);
  CHECK(a.plan.status == b.plan.status);
  CHECK(a.plan.cells == b.plan.cells);
  CHECK(a.plan.message == b.plan.message);
  CHECK(a.plan.gap_pct() == b.plan.gap_pct());
  CHECK(a.plan.flown == b.plan.flown);
  CHECK(a.key_nodes == b.key_nodes);
  CHECK(a.pocket_exit == b.pocket_exit);
  CHECK(a.via_m.has_value() == b.via_m.has_value());
}

}  // namespace

TEST_CASE("A narrower cell graph has the costs of one built afresh", "[planner][graph]") {
  for (const Layout layout : {Layout::hex, Layout::square8}) {
    INFO(to_string(layout));
    auto w = blob_world(layout, 30, 30, 7, 8, 4);
    const CellGraph known(w->map, w->model);
    check_same_costs(known.costs(), w->costs);
    // Pop-ups: cells blocked (on square8 that also forbids the diagonals cutting their
    // corners) and moves closed, as replan_around's close_blocked does.
    Map narrower = w->map;
    const Grid& g = narrower.grid();
    for (const Cell c : {Cell{10, 10}, Cell{10, 11}, Cell{11, 10}, Cell{20, 5}}) narrower.set_obstacle(c);
    for (int d = 0; d < g.direction_count(); ++d) narrower.close_edge({15, 15}, d);
    narrower.close_edge({3, 4}, 1);
    const CellGraph replan(known, narrower);
    check_same_costs(replan.costs(), EdgeCosts(narrower, w->model));
    // A map that opens what the known one blocked is computed where it has no cost: still exact.
    Map wider = w->map;
    for (int i = 0; i < g.cell_count(); ++i) {
      if (!w->map.is_free(i)) wider.set_obstacle(g.cell(i), false);
    }
    const CellGraph opened(known, wider);
    check_same_costs(opened.costs(), EdgeCosts(wider, w->model));
  }
}

TEST_CASE("A replan on the mission's kept graph answers as one that builds its own", "[planner][graph][replan]") {
  auto w = u_trap_world(20);
  const Grid& g = w->map.grid();
  const CellGraph kept(w->map, w->model);
  const Vec2 from = g.center(w->start);
  // Several replans on the same kept graph, each with other pop-ups, as a mission's are.
  const std::vector<std::vector<Keepout>> rounds{
      {},
      {{g.center({8, 8}), 1500.0}},
      {{g.center({8, 8}), 1500.0}, {g.center({12, 4}), 900.0}},
      {{g.center({5, 14}), 2500.0}},
  };
  for (const Planner& planner : {icaco_planner(), icaco_planner(50.0 * 3600e3), exact_planner(), caco_planner()}) {
    for (std::size_t k = 0; k < rounds.size(); ++k) {
      INFO("round " << k);
      const std::uint64_t seed = 100 + k;
      const ReplanAnswer own = replan_around(w->map, w->model, from, w->goal, rounds[k], 100.0, planner, seed);
      const ReplanAnswer on_kept = replan_around(kept, from, w->goal, rounds[k], 100.0, planner, seed);
      check_same_answer(on_kept, own);
    }
  }
}

TEST_CASE("A pocket exit on the kept graph answers as one that builds its own", "[planner][graph][replan]") {
  // replan_test's pocket: no move out of the vehicle's cell leads on, legs off the graph do.
  Map m(Grid(Layout::hex, 9, 9, 1000.0));
  const Grid& g = m.grid();
  const double dy = -10 * 1000.0 * std::sqrt(3.0) / 2.0;
  for (const Cell c : {Cell{4, 0}, Cell{4, 1}, Cell{4, 2}, Cell{5, 0}, Cell{5, 2}, Cell{5, 3}, Cell{3, 0}, Cell{2, 3}, Cell{1, 2},
                       Cell{1, 3}}) {
    m.set_obstacle(c);
  }
  const Vec2 p{3419.52, 12342.2 + dy};
  const std::vector<Keepout> pops{{{3886.13, 11239.6 + dy}, 1097.31}, {{3841.29, 11385.8 + dy}, 293.053}};
  const CostModel model({zone("t", g.center({2, 6}), 2500.0, 1.0)}, {});
  const CellGraph kept(m, model);
  for (const Planner& planner : {icaco_planner(), exact_planner()}) {
    const ReplanAnswer own = replan_around(m, model, p, {0, 0}, pops, 100.0, planner, 1);
    const ReplanAnswer on_kept = replan_around(kept, p, {0, 0}, pops, 100.0, planner, 1);
    REQUIRE(own.pocket_exit);
    check_same_answer(on_kept, own);
  }
}

TEST_CASE("Every planner answers a Problem within Bounds with a typed Status", "[planner]") {
  auto w = u_trap_world(20);
  const CellGraph graph(w->map, w->model);
  const Problem problem = graph.problem(w->start, w->goal);
  const Plan exact = plan_exact(problem);
  REQUIRE(exact.status == Status::ok);
  for (const Planner& planner : {icaco_planner(), icaco_planner(IcacoConfig::paper()), caco_planner(), exact_planner()}) {
    const Plan p = planner(problem, {}, 3);
    INFO(p.message);
    CHECK(p.status == Status::ok);
    REQUIRE_FALSE(p.cells.empty());
    CHECK(p.cells.front() == w->start);
    CHECK(p.cells.back() == w->goal);
    CHECK(p.message.empty());
    CHECK_FALSE(p.flown.empty());
    // The map and model call builds the same Problem.
    CHECK(planner(w->map, w->model, w->start, w->goal, 3).cells == p.cells);
    // Cancelled before it starts: no path to fly, the status says why.
    std::atomic<bool> cancel{true};
    Bounds stop;
    stop.cancel = &cancel;
    const Plan c = planner(problem, stop, 3);
    CHECK(c.status == Status::cancelled);
    CHECK(c.cells.empty());
    CHECK_FALSE(c.gap_pct());
    CHECK(c.message.rfind("cancelled", 0) == 0);
  }
  // The certificate: ICACO's plan carries its gap to the exact optimum; what flies is within
  // max_gap_pct of it, or the exact path.
  const Plan i = icaco_planner()(problem, {}, 3);
  REQUIRE(i.gap_pct());
  CHECK(*i.gap_pct() <= kDefaultMaxGapPct);
  CHECK(i.optimum_cost == exact.optimum_cost);
  const Plan strict = icaco_planner(0.0, 0.0)(problem, {}, 3);
  REQUIRE(strict.gap_pct());
  CHECK(*strict.gap_pct() == 0.0);
  if (strict.flown == "exact") {
    REQUIRE(strict.colony_gap_pct);
    CHECK(*strict.colony_gap_pct > 0.0);
  }
}
