#include "hexnav/mission_planner/exact.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cstdint>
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

}  // namespace

Plan plan_exact(const Problem& problem, const Bounds& bounds) {
  const auto t0 = Clock::now();
  Plan plan;
  if (auto bad = check_problem(problem)) {
    plan.status = Status::invalid_request;
    plan.message = *bad;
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

  std::vector<double> dist(static_cast<std::size_t>(n), kInf);
  std::vector<std::int32_t> parent(static_cast<std::size_t>(n), -1);
  std::vector<HeapEntry> heap;
  heap.reserve(static_cast<std::size_t>(std::min(n, 1 << 16)));
  dist[start] = 0.0;
  heap.push_back({0.0, start});

  constexpr int kPollEvery = 4096;
  int until_poll = kPollEvery;
  bool found = start == goal;
  while (!found && !heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), HeapLess{});
    const HeapEntry top = heap.back();
    heap.pop_back();
    if (top.key > dist[top.node]) continue;  // stale entry (lazy deletion)
    if (top.node == goal) {
      found = true;
      break;
    }
    if (--until_poll == 0) {
      until_poll = kPollEvery;
      if (stop_requested(bounds, why)) break;
    }
    const int row = top.node / cols;
    const auto& delta = offsets.delta[static_cast<std::size_t>(row & 1)];
    for (int d = 0; d < dirs; ++d) {
      const double w = costs.edge(top.node, d);
      if (!(w < kInf)) continue;
      const int next = top.node + delta[static_cast<std::size_t>(d)];
      assert(grid.neighbor(grid.cell(top.node), d) == grid.cell(next));
      const double nd = top.key + w;
      if (nd < dist[next]) {
        dist[next] = nd;
        parent[next] = top.node;
        heap.push_back({nd, next});
        std::push_heap(heap.begin(), heap.end(), HeapLess{});
      }
    }
  }

  if (!found) {
    plan.status = why == Status::ok ? Status::no_path : why;
    plan.message = why == Status::cancelled           ? "cancelled during the search"
                   : why == Status::deadline_exceeded ? "deadline passed during the search"
                                                      : "the goal cannot be reached from the start";
    plan.runtime_ms = elapsed_ms(t0);
    return plan;
  }
  for (int c = goal; c != -1; c = parent[c]) plan.cells.push_back(grid.cell(c));
  std::reverse(plan.cells.begin(), plan.cells.end());
  plan.status = Status::ok;
  plan.cost = dist[goal];
  plan.optimum_cost = plan.cost;  // the gap certificate of an exact plan: 0
  plan.runtime_ms = elapsed_ms(t0);
  return plan;
}

}  // namespace hexnav::planner
