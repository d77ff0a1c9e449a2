#include "hexnav/mission_planner/exact.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <limits>
#include <vector>

namespace hexnav::planner {

namespace {

using Clock = std::chrono::steady_clock;

// Index offsets of the neighbour in each direction, per row parity, in the direction order
// of grid.hpp (clockwise from east). Only used for moves whose EdgeCosts entry is finite,
// which already means "on the grid, free, no corner cutting" (Map::step), so no bounds test
// is needed in the inner loop. Checked against Grid::neighbor in debug builds.
struct Offsets {
  std::array<std::array<int, Grid::kMaxDirections>, 2> delta{};
};

Offsets make_offsets(const Grid& grid) {
  // (dcol, drow) from docs/model.md.
  static constexpr int hex_even[6][2] = {{1, 0}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}};
  static constexpr int hex_odd[6][2] = {{1, 0}, {1, -1}, {0, -1}, {-1, 0}, {0, 1}, {1, 1}};
  static constexpr int sq[8][2] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  Offsets o;
  const int cols = grid.cols();
  for (int d = 0; d < grid.direction_count(); ++d) {
    if (grid.layout() == Layout::hex) {
      o.delta[0][d] = hex_even[d][1] * cols + hex_even[d][0];
      o.delta[1][d] = hex_odd[d][1] * cols + hex_odd[d][0];
    } else {
      o.delta[0][d] = sq[d][1] * cols + sq[d][0];
      o.delta[1][d] = o.delta[0][d];
    }
  }
  return o;
}

struct HeapEntry {
  double key;
  int node;
};

// Min-heap order; equal keys pop the lower cell index first, for deterministic ties.
struct HeapLess {
  bool operator()(const HeapEntry& a, const HeapEntry& b) const {
    return a.key > b.key || (a.key == b.key && a.node > b.node);
  }
};

bool stop_requested(const Bounds& bounds, Status& why) {
  if (bounds.cancel != nullptr && bounds.cancel->load(std::memory_order_relaxed)) {
    why = Status::cancelled;
    return true;
  }
  if (bounds.deadline && Clock::now() >= *bounds.deadline) {
    why = Status::deadline_exceeded;
    return true;
  }
  return false;
}

double elapsed_ms(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// One Dijkstra over cells from `source`, forward (cost from the source) or reverse (cost to
// the source over the moves into it). It stops when the heap's least key passes `limit`
// (settled cells then carry their exact cost, the rest +inf) or, when stop_at >= 0, once that
// cell is settled. parent (may be null) gets each cell's predecessor.
struct Search {
  const Grid& grid;
  const EdgeCosts& costs;
  const Offsets& offsets;
  const Bounds& bounds;
  Status why = Status::ok;

  // then_limit: when stop_at is settled at key F, go on settling up to F (1 + kCostTieTolerance)
  // instead of stopping there (the cost_then_turns objective's search from the start).
  bool run(int source, bool reverse, double limit, int stop_at, std::vector<double>& dist,
           std::vector<std::int32_t>* parent, bool then_limit = false) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const int n = grid.cell_count();
    const int dirs = grid.direction_count();
    const int cols = grid.cols();
    dist.assign(static_cast<std::size_t>(n), kInf);
    std::vector<std::uint8_t> settled(static_cast<std::size_t>(n), 0);
    if (parent != nullptr) parent->assign(static_cast<std::size_t>(n), -1);
    std::vector<HeapEntry> heap;
    heap.reserve(static_cast<std::size_t>(std::min(n, 1 << 16)));
    dist[static_cast<std::size_t>(source)] = 0.0;
    heap.push_back({0.0, source});
    constexpr int kPollEvery = 4096;
    int until_poll = kPollEvery;
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), HeapLess{});
      const HeapEntry top = heap.back();
      heap.pop_back();
      if (settled[static_cast<std::size_t>(top.node)] != 0) continue;  // stale entry (lazy deletion)
      if (top.key > limit) break;
      settled[static_cast<std::size_t>(top.node)] = 1;
      if (top.node == stop_at) {
        if (!then_limit) break;
        limit = top.key + kCostTieTolerance * std::abs(top.key);
      }
      if (--until_poll == 0) {
        until_poll = kPollEvery;
        if (stop_requested(bounds, why)) return false;
      }
      const int row = top.node / cols;
      const auto& delta = offsets.delta[static_cast<std::size_t>(row & 1)];
      for (int d = 0; d < dirs; ++d) {
        // A finite edge(top, d) means the neighbour is on the grid and free; Map::step is
        // symmetric, so the reverse search's move next -> top (direction d + dirs/2) is allowed too.
        const double out = costs.edge(top.node, d);
        if (!(out < kInf)) continue;
        const int next = top.node + delta[static_cast<std::size_t>(d)];
        assert(grid.neighbor(grid.cell(top.node), d) == grid.cell(next));
        const double w = reverse ? costs.edge(next, (d + dirs / 2) % dirs) : out;
        const double nd = top.key + w;
        if (nd < dist[static_cast<std::size_t>(next)]) {
          dist[static_cast<std::size_t>(next)] = nd;
          if (parent != nullptr) (*parent)[static_cast<std::size_t>(next)] = top.node;
          heap.push_back({nd, next});
          std::push_heap(heap.begin(), heap.end(), HeapLess{});
        }
      }
    }
    // Cells not settled within the limit have no exact cost: +inf (never on a tied path).
    for (int c = 0; c < n; ++c) {
      if (settled[static_cast<std::size_t>(c)] == 0) dist[static_cast<std::size_t>(c)] = kInf;
    }
    return true;
  }
};

// The fewest turns from start to goal over the moves of `tight` (a 0-1 breadth-first search
// over (cell, arrival direction); a move in another direction than the arrival costs 1).
// Returns the path's cells (indices), empty when the goal is not reached.
std::vector<int> fewest_turns(const Grid& grid, const Offsets& offsets, int start, int goal,
                              const std::vector<std::uint8_t>& tight, const Bounds& bounds, Status& why) {
  const int n = grid.cell_count();
  const int dirs = grid.direction_count();
  const int cols = grid.cols();
  const int states = n * dirs;
  constexpr int kUnseen = std::numeric_limits<int>::max();
  std::vector<int> turns(static_cast<std::size_t>(states), kUnseen);
  std::vector<std::int32_t> parent(static_cast<std::size_t>(states), -1);  // previous state; -2: from the start
  std::deque<int> queue;
  // The start has no heading: its first move, whatever its direction, is no turn.
  const int row0 = start / cols;
  for (int d = 0; d < dirs; ++d) {
    if (tight[static_cast<std::size_t>(start * dirs + d)] == 0) continue;
    const int next = start + offsets.delta[static_cast<std::size_t>(row0 & 1)][static_cast<std::size_t>(d)];
    const int s = next * dirs + d;
    turns[static_cast<std::size_t>(s)] = 0;
    parent[static_cast<std::size_t>(s)] = -2;
    queue.push_back(s);
  }
  std::vector<std::uint8_t> done(static_cast<std::size_t>(states), 0);
  int reached = -1;
  int until_poll = 4096;
  while (!queue.empty()) {
    const int s = queue.front();
    queue.pop_front();
    if (done[static_cast<std::size_t>(s)] != 0) continue;
    done[static_cast<std::size_t>(s)] = 1;
    const int cell = s / dirs;
    const int arrived = s % dirs;
    if (cell == goal) {
      reached = s;  // the first goal state settled has the fewest turns (0-1 BFS order)
      break;
    }
    if (--until_poll == 0) {
      until_poll = 4096;
      if (stop_requested(bounds, why)) return {};
    }
    const auto& delta = offsets.delta[static_cast<std::size_t>((cell / cols) & 1)];
    const int t = turns[static_cast<std::size_t>(s)];
    // Straight on first, then the others in direction order: deterministic ties.
    for (int k = 0; k < dirs; ++k) {
      const int d = (arrived + k) % dirs;
      if (tight[static_cast<std::size_t>(cell * dirs + d)] == 0) continue;
      const int next = cell + delta[static_cast<std::size_t>(d)];
      const int ns = next * dirs + d;
      const int nt = t + (d == arrived ? 0 : 1);
      if (nt < turns[static_cast<std::size_t>(ns)]) {
        turns[static_cast<std::size_t>(ns)] = nt;
        parent[static_cast<std::size_t>(ns)] = s;
        if (d == arrived) {
          queue.push_front(ns);
        } else {
          queue.push_back(ns);
        }
      }
    }
  }
  std::vector<int> cells;
  if (reached < 0) return cells;
  for (int s = reached; s >= 0; s = parent[static_cast<std::size_t>(s)]) cells.push_back(s / dirs);
  cells.push_back(start);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

void fill_stopped(Plan& plan, Status why, Clock::time_point t0) {
  plan.status = why;
  plan.message = why == Status::cancelled ? "cancelled during the search" : "deadline passed during the search";
  plan.runtime_ms = elapsed_ms(t0);
}

}  // namespace

int count_turns(const Grid& grid, std::span<const Cell> cells) {
  int turns = 0;
  std::optional<int> prev;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const std::optional<int> d = grid.direction_between(cells[i - 1], cells[i]);
    if (prev && d && *d != *prev) ++turns;
    prev = d;
  }
  return turns;
}

Plan plan_exact(const Problem& problem, const Bounds& bounds, ExactObjective objective) {
  const auto t0 = Clock::now();
  Plan plan;
  if (const Result<void> ok = check_problem(problem); !ok.ok()) {
    plan.status = Status::invalid_request;
    plan.message = ok.error().to_string();
    return plan;
  }
  Status why = Status::ok;
  if (stop_requested(bounds, why)) {
    plan.status = why;
    plan.message = why == Status::cancelled ? "cancelled before the search started"
                                            : "deadline passed before the search started";
    plan.runtime_ms = elapsed_ms(t0);
    return plan;
  }

  const Grid& grid = problem.map->grid();
  const EdgeCosts& costs = *problem.costs;
  const int n = grid.cell_count();
  const int dirs = grid.direction_count();
  const int cols = grid.cols();
  const int start = grid.index(problem.start);
  const int goal = grid.index(problem.goal);
  const Offsets offsets = make_offsets(grid);
  constexpr double kInf = std::numeric_limits<double>::infinity();

  Search search{grid, costs, offsets, bounds};
  std::vector<double> from_start;
  std::vector<std::int32_t> parent;
  const bool turns = objective == ExactObjective::cost_then_turns;
  if (!search.run(start, false, kInf, goal, from_start, &parent, turns)) {
    fill_stopped(plan, search.why, t0);
    return plan;
  }
  const double optimum = from_start[static_cast<std::size_t>(goal)];
  if (!(optimum < kInf)) {
    plan.status = Status::no_path;
    plan.message = "the goal cannot be reached from the start";
    plan.runtime_ms = elapsed_ms(t0);
    return plan;
  }
  std::vector<int> path;
  if (objective == ExactObjective::cost_only || start == goal) {
    for (int c = goal; c != -1; c = parent[static_cast<std::size_t>(c)]) path.push_back(c);
    std::reverse(path.begin(), path.end());
  } else {
    // The costs to the goal, settled up to the same limit as the costs from the start.
    const double limit = optimum + kCostTieTolerance * std::abs(optimum);
    std::vector<double> to_goal;
    if (!search.run(goal, true, limit, -1, to_goal, nullptr)) {
      fill_stopped(plan, search.why, t0);
      return plan;
    }
    // The moves on a path of F within the tolerance of F*.
    std::vector<std::uint8_t> tight(static_cast<std::size_t>(n) * static_cast<std::size_t>(dirs), 0);
    for (int u = 0; u < n; ++u) {
      const double fu = from_start[static_cast<std::size_t>(u)];
      if (!(fu < kInf)) continue;
      const auto& delta = offsets.delta[static_cast<std::size_t>((u / cols) & 1)];
      for (int d = 0; d < dirs; ++d) {
        const double w = costs.edge(u, d);
        if (!(w < kInf)) continue;
        const int v = u + delta[static_cast<std::size_t>(d)];
        if (fu + w + to_goal[static_cast<std::size_t>(v)] <= limit) tight[static_cast<std::size_t>(u * dirs + d)] = 1;
      }
    }
    path = fewest_turns(grid, offsets, start, goal, tight, bounds, why);
    if (why != Status::ok) {
      fill_stopped(plan, why, t0);
      return plan;
    }
    // Tied moves chain into a path that revisits a cell only with moves of cost ~0 (F = k2 C
    // with k2 0 outside the zones): then the plain Dijkstra path, whose turns are not the fewest.
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(n), 0);
    bool simple = !path.empty();
    for (const int c : path) {
      if (seen[static_cast<std::size_t>(c)]++ != 0) simple = false;
    }
    if (!simple) {
      path.clear();
      for (int c = goal; c != -1; c = parent[static_cast<std::size_t>(c)]) path.push_back(c);
      std::reverse(path.begin(), path.end());
    }
  }
  for (const int c : path) plan.cells.push_back(grid.cell(c));
  double cost = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const int d = *grid.direction_between(plan.cells[k], plan.cells[k + 1]);
    cost += costs.edge(path[k], d);
  }
  plan.status = Status::ok;
  plan.cost = cost;
  plan.optimum_cost = optimum;  // the certificate of an exact plan: gap 0 (up to the tolerance)
  if (objective == ExactObjective::cost_then_turns) plan.optimum_turns = count_turns(grid, plan.cells);
  plan.optimum_cells = plan.cells;
  plan.runtime_ms = elapsed_ms(t0);
  return plan;
}

}  // namespace hexnav::planner
