#pragma once

// The one planner interface (docs/mission-planner.md#the-planner-interface): a Planner takes a
// Problem (map, edge costs, start, goal), Bounds (iterations, deadline, cancel flag) and a seed
// and returns a Plan (Status, cells, cost, the certificate: the exact optimum and the gap to
// it, and what flies). `hexnav plan`, `hexnav fly`, the planner service, replans and fleets all
// call planners through it; a CellGraph is where a map's Problem is built.

#include <concepts>
#include <cstdint>
#include <functional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/plan.hpp"

namespace hexnav::planner {

// A map with the cost of every move on it under a cost model: what a Problem points to, built
// once per map and kept as long as the map and its threats stay (the planner service keeps a
// mission's between its replans: adapter::mission_graph). Owns copies of the map and the model, so its Problems stay
// valid as long as it does; neither copyable nor movable for the same reason.
class CellGraph {
 public:
  CellGraph(Map map, const CostModel& model) : map_(std::move(map)), model_(model), costs_(map_, model_) {}
  // `narrower` (the map of `known` with cells blocked or moves closed: a replan's pop-ups) under
  // known's model, each move's cost taken from `known` where it has one. The same costs as
  // CellGraph(narrower, known.model()), without computing the threat exposure of every move again.
  CellGraph(const CellGraph& known, Map narrower)
      : map_(std::move(narrower)), model_(known.model_), costs_(map_, model_, known.costs_) {}
  CellGraph(const CellGraph&) = delete;
  CellGraph& operator=(const CellGraph&) = delete;

  const Map& map() const { return map_; }
  const CostModel& model() const { return model_; }
  const EdgeCosts& costs() const { return costs_; }
  Problem problem(Cell start, Cell goal) const { return {&map_, &costs_, start, goal}; }

 private:
  Map map_;
  CostModel model_;
  EdgeCosts costs_;
};

// A planner: Problem + Bounds + seed -> Plan. The Problem's map and costs outlive the call.
// The call with a map and a cost model builds the Problem (a CellGraph) first: for callers that
// plan on a map once.
class Planner {
 public:
  using Fn = std::function<Plan(const Problem& problem, const Bounds& bounds, std::uint64_t seed, const ProgressFn& progress)>;

  Planner() = default;
  template <typename F>
    requires(!std::is_same_v<F, Planner> &&
             std::is_invocable_r_v<Plan, const F&, const Problem&, const Bounds&, std::uint64_t, const ProgressFn&>)
  Planner(F fn) : fn_(std::move(fn)) {}  // NOLINT(google-explicit-constructor): planners are functions

  Plan operator()(const Problem& problem, const Bounds& bounds, std::uint64_t seed, const ProgressFn& progress = {}) const {
    return fn_(problem, bounds, seed, progress);
  }
  Plan operator()(const Map& map, const CostModel& model, Cell start, Cell goal, std::uint64_t seed,
                  const Bounds& bounds = {}) const {
    const CellGraph graph(map, model);
    return fn_(graph.problem(start, goal), bounds, seed, {});
  }
  explicit operator bool() const { return static_cast<bool>(fn_); }

 private:
  Fn fn_;
};

// The mission planners: what `hexnav fly` and the planner service fly. Their Plan has cells only
// when it is a path to fly (status ok, or, for an anytime ICACO run, the best path by the
// deadline); otherwise cells are empty and message reads "<status>: <why>". Plan::flown and
// flown_why say whose path it is and why. bounds.cancel stops a run early (a cancelled run
// answers no cells); an uncancelled one is the same with or without the flag.
//
// ICACO with its default preset (docs/mission-planner.md), the mission planner's algorithm.
// deadline_ms > 0 makes it anytime (docs/mission-planner.md#anytime-replans): each call stops
// at deadline_ms after it starts and answers the best path found so far with its certified gap
// (deadline_hit()); when no ant has reached the goal by then, the exact (Dijkstra) path, gap 0,
// saying so in the message. A run ends when its colony converges (IcacoConfig::
// stop_after_stagnant_iterations), the deadline passes or the iterations run out; never on the
// certified optimum.
// What flies (docs/mission-planner.md "What flies"): ICACO's plan when its certified gap is at
// most max_gap_pct, else the exact fewest-turn path (Plan::optimum_cells, computed beside the
// colony), with colony_gap_pct the colony's own gap.
inline constexpr double kDefaultMaxGapPct = 1.0;
Planner icaco_planner(double deadline_ms = 0.0, double max_gap_pct = kDefaultMaxGapPct);
// The mission planner's max_gap_pct unless told otherwise is kDefaultMaxGapPct, 1 %: ICACO's
// misses on unseen maps are mostly 0.1-1.5 % above the optimum, and the flown trajectory's F
// differs from its cell path's by about as much (IDWA cuts the corners), so below 1 % the
// colony's plan is as good to fly; above it the exact path is measurably cheaper and costs
// nothing more to fly.
//
// The deadline replans get unless a mission says otherwise (the planner service's
// --replan-deadline-ms, adapter::Mission::replan_deadline_ms).
inline constexpr double kDefaultReplanDeadlineMs = 50.0;
// ICACO with the given config (a preset or a reading, e.g. IcacoConfig::paper() for Table 2),
// no fallback.
Planner icaco_planner(const IcacoConfig& config);
// The classic CACO baseline (Table 1 parameters).
Planner caco_planner();
// Exact Dijkstra (fast, for tests that are about flying, not planning).
Planner exact_planner();

// The anytime run behind icaco_planner(deadline_ms) and `hexnav plan --deadline-ms`: `colony`
// planned within `bounds`; when the deadline passed before any ant reached the goal, the exact
// (Dijkstra) plan instead, with status deadline_exceeded, its message kExactFallbackMessage,
// and a gap of 0. Otherwise the colony's plan unchanged.
inline constexpr std::string_view kExactFallbackMessage = "deadline passed before an ant reached the goal: the exact path";
Plan plan_anytime(const Icaco& colony, const Problem& problem, const Bounds& bounds, std::uint64_t seed,
                  const ProgressFn& progress = {});

}  // namespace hexnav::planner
