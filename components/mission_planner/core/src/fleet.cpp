#include "hexnav/mission_planner/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hexnav/common/path.hpp"

namespace hexnav::planner {

double share_window_s(const Grid& grid, const FleetPlanOptions& options) {
  return (grid.spacing_m() + 2.0 * options.separation_m) / options.speed_mps;
}

std::vector<TimedCell> timed_cells(const Grid& grid, std::span<const Cell> cells, double launch_s, double speed_mps) {
  std::vector<TimedCell> out;
  out.reserve(cells.size());
  double flown = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) flown += distance(grid.center(cells[i - 1]), grid.center(cells[i]));
    out.push_back({cells[i], launch_s + flown / speed_mps});
  }
  return out;
}

std::vector<int> shared_cells(std::span<const TimedCell> path, std::span<const std::vector<TimedCell>> earlier,
                              double window_s) {
  std::vector<int> out;
  for (std::size_t k = 0; k < path.size(); ++k) {
    bool shared = false;
    for (const std::vector<TimedCell>& other : earlier) {
      for (const TimedCell& o : other) {
        if (o.cell == path[k].cell && std::abs(o.t_s - path[k].t_s) < window_s) {
          shared = true;
          break;
        }
      }
      if (shared) break;
    }
    if (shared) out.push_back(static_cast<int>(k));
  }
  return out;
}

FleetPlan plan_fleet(const Map& map, const CostModel& model, std::span<const FleetMember> members,
                     const FleetPlanOptions& options, const Planner& planner, std::uint64_t seed, const Bounds& bounds) {
  const Grid& grid = map.grid();
  const double window = share_window_s(grid, options);
  const double k1 = model.weights().k1;
  FleetPlan fp;
  const CellGraph graph(map, model);  // every member's first round plans on it
  std::vector<std::vector<TimedCell>> timed;  // of the members planned so far (with a path)
  for (std::size_t i = 0; i < members.size(); ++i) {
    const FleetMember& m = members[i];
    const std::uint64_t s = member_seed(seed, i);
    Plan best = planner(graph.problem(m.start, m.goal), bounds, s);
    // The member's own problem's optimum: a penalised round's certificate is against its
    // penalised costs, not the mission's, so the chosen path's gap is measured against this.
    const std::optional<double> optimum = best.gap_pct() ? best.optimum_cost : std::nullopt;
    const std::optional<int> optimum_turns = best.optimum_turns;
    bool penalised_best = false;
    double best_ms = best.runtime_ms;
    std::vector<int> best_shared;
    double best_cost = std::numeric_limits<double>::infinity();
    if (!best.cells.empty()) {
      best_shared = shared_cells(timed_cells(grid, best.cells, m.launch_s, options.speed_mps), timed, window);
      best_cost = path_metrics(map, model, best.cells).cost.cost;
    }
    int rounds = 1;
    // Penalised replans: every cell found shared so far is a costly zone (they accumulate).
    std::vector<ThreatZone> zones = model.zones();
    std::vector<Cell> penalised;
    std::vector<int> last_shared = best_shared;
    std::vector<Cell> last_cells = best.cells;
    while (k1 > 0 && options.share_cost > 0 && !last_shared.empty() && rounds < options.rounds) {
      for (int k : last_shared) {
        const Cell c = last_cells[static_cast<std::size_t>(k)];
        if (std::find(penalised.begin(), penalised.end(), c) != penalised.end()) continue;
        penalised.push_back(c);
        ThreatZone z;
        z.name = "fleet-share-" + to_string(c);
        z.center_m = grid.center(c);
        z.radius_m = 0.5 * grid.spacing_m();
        z.cost_per_km = UncertainDistribution::constant(options.share_cost / (k1 * grid.spacing_m() / 1000.0));
        zones.push_back(std::move(z));
      }
      const CostModel penalised_model(zones, model.weights());
      Plan a = planner(map, penalised_model, m.start, m.goal, s + static_cast<std::uint64_t>(rounds), bounds);
      ++rounds;
      best_ms += a.runtime_ms;
      if (a.cells.empty()) break;
      last_cells = a.cells;
      last_shared = shared_cells(timed_cells(grid, a.cells, m.launch_s, options.speed_mps), timed, window);
      const double cost = path_metrics(map, model, a.cells).cost.cost;
      if (last_shared.size() < best_shared.size() || (last_shared.size() == best_shared.size() && cost < best_cost)) {
        best = std::move(a);
        best_shared = last_shared;
        best_cost = cost;
        penalised_best = true;
      }
    }
    if (penalised_best) {
      // The certificate against the member's own problem: the path's F there and its optimum.
      best.cost = best_cost;
      best.optimum_cost = certified_gap_pct(best_cost, optimum) ? optimum : std::nullopt;
      best.optimum_turns = optimum_turns;
      if (!best.flown_why.empty()) best.flown_why += "; a penalised fleet round (cells shared with earlier members cost more)";
    }
    best.runtime_ms = best_ms;
    if (!best.cells.empty()) timed.push_back(timed_cells(grid, best.cells, m.launch_s, options.speed_mps));
    fp.shared.push_back(static_cast<int>(best_shared.size()));
    fp.rounds.push_back(rounds);
    fp.plans.push_back(std::move(best));
  }
  return fp;
}

}  // namespace hexnav::planner
