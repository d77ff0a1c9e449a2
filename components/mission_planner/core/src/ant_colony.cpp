// Over 500 lines on purpose: the colony both ICACO and CACO run (walks, dead ends, pheromone,
// the worker pool). The ants' inner loop and what it calls stay in one translation unit so the
// compiler can inline across them.
#include "ant_colony.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <utility>

namespace hexnav::planner::detail {

Rng ant_rng(std::uint64_t seed, int iteration, int ant) {
  std::uint64_t key = seed;
  const std::uint64_t mixed = splitmix64(key);
  return Rng(mixed ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(iteration)) << 32 |
                      static_cast<std::uint32_t>(ant)));
}

ColonyGraph::ColonyGraph(const Problem& problem) : map(problem.map) {
  const Grid& grid = map->grid();
  const EdgeCosts& costs = *problem.costs;
  cells = grid.cell_count();
  dirs = grid.direction_count();
  turn_classes = dirs / 2 + 1;
  start = grid.index(problem.start);
  goal = grid.index(problem.goal);
  const auto slots = static_cast<std::size_t>(cells) * static_cast<std::size_t>(dirs);
  neighbor.assign(slots, -1);
  edge.assign(slots, -1);
  move_cost.assign(slots, std::numeric_limits<double>::infinity());
  move_length_km.assign(slots, 0.0);
  for (int i = 0; i < cells; ++i) {
    if (!map->is_free(i)) continue;
    ++free_count;
    const Cell from = grid.cell(i);
    for (int d = 0; d < dirs; ++d) {
      const auto to = map->step(from, d);
      const double w = costs.edge(i, d);
      if (!to || !(w < std::numeric_limits<double>::infinity())) continue;
      const int j = grid.index(*to);
      const std::size_t k = static_cast<std::size_t>(i * dirs + d);
      neighbor[k] = j;
      move_cost[k] = w;
      move_length_km[k] = grid.step_length_m(d) / 1000.0;
      const int back = j * dirs + (d + dirs / 2) % dirs;
      // Map::step is symmetric, so the reverse move of an earlier cell already has its id.
      edge[k] = (j < i && edge[static_cast<std::size_t>(back)] >= 0) ? edge[static_cast<std::size_t>(back)]
                                                                      : edge_count++;
    }
  }
  for (int prev = -1; prev < dirs; ++prev) {
    for (int d = 0; d < dirs; ++d) {
      int k = 0;
      if (prev >= 0) {
        k = std::abs(prev - d);
        k = std::min(k, dirs - k);
      }
      turn_class[static_cast<std::size_t>(prev + 1)][static_cast<std::size_t>(d)] = static_cast<std::uint8_t>(k);
    }
  }
}

int ColonyGraph::direction(int from, int to) const {
  for (int d = 0; d < dirs; ++d) {
    if (neighbor[static_cast<std::size_t>(from * dirs + d)] == to) return d;
  }
  return -1;
}

double ColonyGraph::turn_angle_rad(int turn_class_index) const {
  return turn_class_index * 2.0 * std::numbers::pi / dirs;
}

double path_cost(const ColonyGraph& graph, const AntPath& path) {
  double sum = 0.0;
  for (std::size_t k = 0; k < path.dirs.size(); ++k) {
    sum += graph.move_cost[static_cast<std::size_t>(path.cells[k] * graph.dirs + path.dirs[k])];
  }
  return sum;
}

double path_length_km(const ColonyGraph& graph, const AntPath& path) {
  double sum = 0.0;
  for (std::size_t k = 0; k < path.dirs.size(); ++k) {
    sum += graph.move_length_km[static_cast<std::size_t>(path.cells[k] * graph.dirs + path.dirs[k])];
  }
  return sum;
}

std::vector<double> length_to_goal(const ColonyGraph& graph) {
  const int dirs = graph.dirs;
  const auto n = static_cast<std::size_t>(graph.cells);
  const double spacing_km = graph.map->grid().spacing_m() / 1000.0;
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  struct Entry {
    double key;
    int node;
  };
  // Min-heap; equal keys pop the lower cell first (deterministic).
  const auto after = [](const Entry& a, const Entry& b) { return a.key > b.key || (a.key == b.key && a.node > b.node); };
  std::vector<Entry> heap;
  heap.reserve(n);
  d[static_cast<std::size_t>(graph.goal)] = 0.0;
  heap.push_back({0.0, graph.goal});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), after);
    const Entry top = heap.back();
    heap.pop_back();
    if (top.key > d[static_cast<std::size_t>(top.node)]) continue;  // stale
    for (int dir = 0; dir < dirs; ++dir) {
      // Moves are symmetric (Map::step), and so are their lengths.
      const auto k = static_cast<std::size_t>(top.node * dirs + dir);
      const int p = graph.neighbor[k];
      if (p < 0) continue;
      const double nd = top.key + graph.move_length_km[k] / spacing_km;
      if (nd < d[static_cast<std::size_t>(p)]) {
        d[static_cast<std::size_t>(p)] = nd;
        heap.push_back({nd, p});
        std::push_heap(heap.begin(), heap.end(), after);
      }
    }
  }
  return d;
}

int path_turns(const AntPath& path) {
  int turns = 0;
  for (std::size_t k = 1; k < path.dirs.size(); ++k) turns += path.dirs[k] != path.dirs[k - 1] ? 1 : 0;
  return turns;
}

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// About 10-50 us of spinning before sleeping: long enough to bridge the serial pheromone
// update between two iterations, short enough not to steal a core from another process.
constexpr int kSpins = 2000;

}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) threads_.emplace_back([this, i] { worker_main(i); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true, std::memory_order_relaxed);
  epoch_.fetch_add(1, std::memory_order_release);
  epoch_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerPool::run_impl(Job job, void* ctx) {
  ++runs_;
  if (threads_.empty()) {
    job(ctx, 0);
    return;
  }
  job_ = job;
  ctx_ = ctx;
  // The previous run has drained (count 0), so no worker reads job_/ctx_ now; the release store
  // publishes them to the workers that join (their CAS acquires).
  const std::uint32_t epoch = epoch_.load(std::memory_order_relaxed) + 1;
  gate_.store(kOpen | tag_of(epoch), std::memory_order_release);
  epoch_.store(epoch, std::memory_order_release);
  epoch_.notify_all();
  job(ctx, 0);
  // Close the run: a worker that has not joined by now never will, and the caller waits only
  // for those inside.
  std::uint32_t g = gate_.fetch_and(~kOpen, std::memory_order_acq_rel) & ~kOpen;
  for (int spin = 0; (g & kCountMask) != 0; ++spin) {
    if (spin < kSpins) {
      cpu_relax();
    } else {
      gate_.wait(g, std::memory_order_acquire);
    }
    g = gate_.load(std::memory_order_acquire);
  }
}

void WorkerPool::worker_main(int index) {
  std::uint32_t seen = 0;
  for (;;) {
    std::uint32_t now = epoch_.load(std::memory_order_acquire);
    for (int spin = 0; now == seen; ++spin) {
      if (spin < kSpins) {
        cpu_relax();
      } else {
        epoch_.wait(seen, std::memory_order_acquire);
      }
      now = epoch_.load(std::memory_order_acquire);
    }
    seen = now;
    if (stop_.load(std::memory_order_relaxed)) return;
    // Join run `now` if it is still open; a later run (the caller moved on while this thread
    // was not scheduled) is joined on the next turn of the loop, as epoch_ has moved too.
    std::uint32_t g = gate_.load(std::memory_order_acquire);
    bool joined = false;
    while ((g & kOpen) != 0 && (g & ~kOpen & ~kCountMask) == tag_of(now)) {
      if (gate_.compare_exchange_weak(g, g + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
        joined = true;
        break;
      }
    }
    if (!joined) continue;
    joined_.fetch_add(1, std::memory_order_relaxed);
    job_(ctx_, index);
    const std::uint32_t after = gate_.fetch_sub(1, std::memory_order_acq_rel) - 1;
    if ((after & kOpen) == 0 && (after & kCountMask) == 0) gate_.notify_one();
  }
}

Colony::Colony(const ColonyGraph& graph, const ColonySettings& settings, std::vector<double> weight)
    : graph_(graph),
      settings_(settings),
      weight_(std::move(weight)),
      tau_(static_cast<std::size_t>(graph.edge_count), 1.0),
      tau_alpha_(static_cast<std::size_t>(graph.edge_count), 1.0),
      product_(weight_.size(), 0.0),
      scratch_(static_cast<std::size_t>(settings.threads)),
      pool_(settings.threads) {
  classes_ = weight_.size() == static_cast<std::size_t>(graph.cells * graph.dirs) ? 1 : graph.turn_classes;
  assert(weight_.size() == static_cast<std::size_t>(graph.cells * graph.dirs * classes_));
  adj_ = graph.neighbor;
  for (int& j : adj_) {
    if (j < 0) j = graph.cells;  // the sentinel
  }
  goal_dir_.assign(static_cast<std::size_t>(graph.cells), -1);
  for (int i = 0; i < graph.cells; ++i) {
    for (int d = graph.dirs - 1; d >= 0; --d) {  // the lowest direction wins, as the walk's scan did
      if (graph.neighbor[static_cast<std::size_t>(i * graph.dirs + d)] == graph.goal) {
        goal_dir_[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(d);
      }
    }
  }
  const int longest = graph.free_count + 1;
  for (auto& s : scratch_) {
    s.mark.assign(static_cast<std::size_t>(graph.cells) + 1, 0);  // + the sentinel
    s.path.reserve(longest);
    s.best.reserve(longest);
  }
  if (settings_.keep_all_paths) {
    paths_.resize(static_cast<std::size_t>(settings_.ants));
    for (auto& p : paths_) p.reserve(longest);
  }
  iteration_best_.reserve(longest);
}

double Colony::pow_alpha(double tau) const {
  const double a = settings_.alpha;
  if (a == 1.0) return tau;
  if (a == 1.5) return tau * std::sqrt(tau);
  if (a == 2.0) return tau * tau;
  return std::pow(tau, a);
}

void Colony::set_all(double tau) {
  std::fill(tau_.begin(), tau_.end(), tau);
  std::fill(tau_alpha_.begin(), tau_alpha_.end(), pow_alpha(tau));
}

void Colony::evaporate(double keep) {
  // (keep * tau)^alpha = keep^alpha * tau^alpha: one multiply per edge, no pow.
  const double keep_alpha = pow_alpha(keep);
  for (std::size_t e = 0; e < tau_.size(); ++e) {
    tau_[e] *= keep;
    tau_alpha_[e] *= keep_alpha;
  }
}

void Colony::deposit(const AntPath& path, double amount) {
  for (std::size_t k = 0; k < path.dirs.size(); ++k) {
    const auto e = static_cast<std::size_t>(graph_.edge[static_cast<std::size_t>(path.cells[k] * graph_.dirs + path.dirs[k])]);
    tau_[e] += amount;
    tau_alpha_[e] = pow_alpha(tau_[e]);
  }
}

void Colony::clamp(double lo, double hi) {
  const double lo_alpha = pow_alpha(lo);
  const double hi_alpha = pow_alpha(hi);
  for (std::size_t e = 0; e < tau_.size(); ++e) {
    if (tau_[e] < lo) {
      tau_[e] = lo;
      tau_alpha_[e] = lo_alpha;
    } else if (tau_[e] > hi) {
      tau_[e] = hi;
      tau_alpha_[e] = hi_alpha;
    }
  }
}

bool Colony::walk(int ant, Rng& rng, Scratch& s) const {
  if (++s.stamp == 0) {  // wrapped: old marks would alias the new stamp
    std::fill(s.mark.begin(), s.mark.end(), 0);
    s.stamp = 1;
  }
  const std::uint32_t stamp = s.stamp;
  const int dirs = graph_.dirs;
  const int classes = classes_;
  const int goal = graph_.goal;
  const int* adj = adj_.data();
  const std::int8_t* goal_dir = goal_dir_.data();
  const double* product = product_.data();
  std::uint32_t* mark = s.mark.data();
  mark[graph_.cells] = stamp;  // the sentinel: never a candidate
  AntPath& path = s.path;
  path.cells.clear();
  path.dirs.clear();
  path.ant = ant;
  path.cost = std::numeric_limits<double>::infinity();

  int cur = graph_.start;
  int prev_dir = -1;
  mark[cur] = stamp;
  path.cells.push_back(cur);
  std::array<double, Grid::kMaxDirections> cumulative{};
  std::array<int, Grid::kMaxDirections> choice{};
  for (int moves = 0; moves < settings_.walk_step_cap; ++moves) {
    if (const int gd = goal_dir[cur]; gd >= 0) {  // the goal is taken at once (docs/model.md)
      path.cells.push_back(goal);
      path.dirs.push_back(static_cast<std::uint8_t>(gd));
      return true;
    }
    const int base = cur * dirs;
    const double* w = product + static_cast<std::ptrdiff_t>(base) * classes;
    // One class: every turn reads class 0 (row 0 of turn_class, the "no heading yet" row, is
    // all 0).
    const auto& turn = graph_.turn_class[static_cast<std::size_t>(classes == 1 ? 0 : prev_dir + 1)];
    int count = 0;
    double total = 0.0;
    for (int d = 0; d < dirs; ++d) {
      if (mark[adj[base + d]] == stamp) continue;  // taken, dead, or no move (the sentinel)
      total += w[d * classes + turn[static_cast<std::size_t>(d)]];
      cumulative[static_cast<std::size_t>(count)] = total;
      choice[static_cast<std::size_t>(count)] = d;
      ++count;
    }
    if (count == 0) {
      // Dead end ("deadlock", Fig. 3): step back; cur stays marked, so this ant never
      // enters it again. Without backtracking the ant dies here.
      if (path.cells.size() == 1 || !settings_.backtrack) return false;
      path.cells.pop_back();
      path.dirs.pop_back();
      cur = path.cells.back();
      prev_dir = path.dirs.empty() ? -1 : path.dirs.back();
      continue;
    }
    int pick = count - 1;
    const double u = rng.uniform01();
    if (total > 0.0 && total < std::numeric_limits<double>::infinity()) {
      const double r = u * total;
      for (int c = 0; c < count - 1; ++c) {
        if (r < cumulative[static_cast<std::size_t>(c)]) {
          pick = c;
          break;
        }
      }
    } else {
      // Every weight underflowed: nothing to prefer, choose uniformly.
      pick = std::min(count - 1, static_cast<int>(u * count));
    }
    const int d = choice[static_cast<std::size_t>(pick)];
    cur = adj[base + d];
    prev_dir = d;
    mark[cur] = stamp;
    path.cells.push_back(cur);
    path.dirs.push_back(static_cast<std::uint8_t>(d));
  }
  return false;  // walk cap reached
}

namespace {

bool same_cost(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}); }

bool better(const AntPath& a, const AntPath& b, bool prefer_fewer_turns) {
  if (prefer_fewer_turns && a.valid() && b.valid() && same_cost(a.cost, b.cost)) {
    const int ta = path_turns(a);
    const int tb = path_turns(b);
    if (ta != tb) return ta < tb;
    return a.ant < b.ant;
  }
  return a.cost < b.cost || (a.cost == b.cost && a.ant < b.ant);
}

}  // namespace

Status Colony::walk_all(std::uint64_t seed, int iteration, const StopCheck& stop) {
  const int classes = classes_;
  const std::size_t slots = graph_.edge.size();
  for (std::size_t k = 0; k < slots; ++k) {
    const int e = graph_.edge[k];
    if (e < 0) continue;  // product_ stays 0, as weight_ is
    const double ta = tau_alpha_[static_cast<std::size_t>(e)];
    for (int t = 0; t < classes; ++t) {
      const std::size_t i = k * static_cast<std::size_t>(classes) + static_cast<std::size_t>(t);
      product_[i] = ta * weight_[i];
    }
  }
  next_ant_.store(0, std::memory_order_relaxed);
  abort_.store(0, std::memory_order_relaxed);
  for (auto& s : scratch_) {
    s.best.cells.clear();
    s.best.dirs.clear();
    s.best.cost = std::numeric_limits<double>::infinity();
    s.best.ant = -1;
    s.arrived = 0;
    s.failed = 0;
  }
  const int ants = settings_.ants;
  auto job = [&](int thread) {
    Scratch& s = scratch_[static_cast<std::size_t>(thread)];
    constexpr int kChunk = 4;
    for (;;) {
      if (abort_.load(std::memory_order_relaxed) != 0) return;
      const int first = next_ant_.fetch_add(kChunk, std::memory_order_relaxed);
      if (first >= ants) return;
      if (const Status why = stop.poll(); why != Status::ok) {
        abort_.store(static_cast<int>(why), std::memory_order_relaxed);
        return;
      }
      const int last = std::min(ants, first + kChunk);
      for (int a = first; a < last; ++a) {
        Rng rng = ant_rng(seed, iteration, a);
        if (walk(a, rng, s)) {
          s.path.cost = path_cost(graph_, s.path);
          ++s.arrived;
          if (settings_.keep_all_paths) paths_[static_cast<std::size_t>(a)].assign(s.path);
          if (better(s.path, s.best, settings_.prefer_fewer_turns)) s.best.assign(s.path);
        } else {
          ++s.failed;
          if (settings_.keep_all_paths) {
            AntPath& p = paths_[static_cast<std::size_t>(a)];
            p.cells.clear();
            p.dirs.clear();
            p.cost = std::numeric_limits<double>::infinity();
            p.ant = a;
          }
        }
      }
    }
  };
  pool_.run(job);
  if (const int why = abort_.load(std::memory_order_relaxed); why != 0) return static_cast<Status>(why);

  arrived_ = 0;
  failed_ = 0;
  const Scratch* best = nullptr;
  for (const auto& s : scratch_) {
    arrived_ += s.arrived;
    failed_ += s.failed;
    if (s.best.valid() && (best == nullptr || better(s.best, best->best, settings_.prefer_fewer_turns))) best = &s;
  }
  if (best != nullptr) {
    iteration_best_.assign(best->best);
  } else {
    iteration_best_.cells.clear();
    iteration_best_.dirs.clear();
    iteration_best_.cost = std::numeric_limits<double>::infinity();
    iteration_best_.ant = -1;
  }
  return Status::ok;
}

LocalSearch::LocalSearch(const ColonyGraph& graph, int depth, int line_window, int span)
    : graph_(graph), depth_(depth), line_window_(std::min(line_window, span)), span_(span), pos_(static_cast<std::size_t>(graph.cells), -1) {
  prefix_.reserve(static_cast<std::size_t>(graph.free_count + 2));
  scratch_.reserve(graph.free_count + 1);
}

void LocalSearch::search(int from_pos, int cell, int len, double acc, std::array<int, 8>& stack, Best& best) {
  const int dirs = graph_.dirs;
  const double reachable_saving = prefix_.back() - prefix_[static_cast<std::size_t>(from_pos)];
  for (int d = 0; d < dirs; ++d) {
    const auto k = static_cast<std::size_t>(cell * dirs + d);
    const int next = graph_.neighbor[k];
    if (next < 0) continue;
    const double cost = acc + graph_.move_cost[k];
    if (reachable_saving - cost <= best.saving) continue;  // cannot beat the best found
    const int p = pos_[static_cast<std::size_t>(next)];
    if (p >= 0) {
      // Back on the path: a detour replacing the stretch from_pos .. p. Not through path
      // cells (that would revisit them), not backwards, not the path's own next move.
      if (p <= from_pos || (len == 0 && p == from_pos + 1) || p - from_pos > span_) continue;
      const double saving = prefix_[static_cast<std::size_t>(p)] - prefix_[static_cast<std::size_t>(from_pos)] - cost;
      if (saving > best.saving) {
        best.saving = saving;
        best.to = p;
        best.len = len;
        std::copy(stack.begin(), stack.begin() + len, best.cells.begin());
      }
      continue;
    }
    if (len + 1 >= depth_) continue;
    if (std::find(stack.begin(), stack.begin() + len, next) != stack.begin() + len) continue;
    stack[static_cast<std::size_t>(len)] = next;
    search(from_pos, next, len + 1, cost, stack, best);
  }
}

double LocalSearch::line_cost(int from, int to, double nudge, double budget, std::vector<int>& out) const {
  constexpr double kFail = std::numeric_limits<double>::infinity();
  const Grid& grid = graph_.map->grid();
  const int cols = grid.cols();
  const int r0 = from / cols;
  const int c0 = from % cols;
  const int r1 = to / cols;
  const int c1 = to % cols;
  const bool hex = grid.layout() == Layout::hex;
  const Axial a = hex ? axial_of({r0, c0}) : Axial{static_cast<double>(c0), static_cast<double>(r0)};
  const Axial b = hex ? axial_of({r1, c1}) : Axial{static_cast<double>(c1), static_cast<double>(r1)};
  const double dq = b.q - a.q;
  const double dr = b.r - a.r;
  const int n = moves_between(from, to);
  out.clear();
  out.push_back(from);
  double cost = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    // Red Blob Games' line drawing; the nudge breaks ties when the line runs exactly along
    // cell edges.
    const Axial p{a.q + dq * t + nudge, a.r + dr * t + nudge};
    const Cell c = hex ? hex_round(p) : Cell{static_cast<int>(std::floor(p.r + 0.5)), static_cast<int>(std::floor(p.q + 0.5))};
    if (!grid.contains(c)) return kFail;
    const int cell = grid.index(c);
    if (k < n && pos_[static_cast<std::size_t>(cell)] >= 0) return kFail;  // would revisit the path
    const int d = graph_.direction(out.back(), cell);
    if (d < 0) return kFail;  // obstacle, corner cut, or not adjacent
    cost += graph_.move_cost[static_cast<std::size_t>(out.back() * graph_.dirs + d)];
    if (cost >= budget) return kFail;
    out.push_back(cell);
  }
  return out.back() == to ? cost : kFail;
}

int open_grid_moves(const Grid& grid, Cell a, Cell b) {
  if (grid.layout() == Layout::square8) return std::max(std::abs(b.row - a.row), std::abs(b.col - a.col));
  const int qa = a.col - (a.row - (a.row & 1)) / 2;
  const int qb = b.col - (b.row - (b.row & 1)) / 2;
  const int dq = qb - qa;
  const int dr = b.row - a.row;
  return (std::abs(dq) + std::abs(dr) + std::abs(dq + dr)) / 2;
}

int LocalSearch::moves_between(int a, int b) const {
  const Grid& grid = graph_.map->grid();
  return open_grid_moves(grid, grid.cell(a), grid.cell(b));
}

void LocalSearch::rebuild_dirs(AntPath& path) const {
  path.dirs.clear();
  for (std::size_t k = 0; k + 1 < path.cells.size(); ++k) {
    const int d = graph_.direction(path.cells[k], path.cells[k + 1]);
    assert(d >= 0);
    path.dirs.push_back(static_cast<std::uint8_t>(d));
  }
}

bool LocalSearch::shortcut_lines(AntPath& path) {
  const int n = static_cast<int>(path.cells.size());
  prefix_.assign(1, 0.0);
  for (int k = 0; k + 1 < n; ++k) {
    prefix_.push_back(prefix_.back() + graph_.move_cost[static_cast<std::size_t>(path.cells[k] * graph_.dirs + path.dirs[k])]);
    pos_[static_cast<std::size_t>(path.cells[k])] = k;
  }
  pos_[static_cast<std::size_t>(path.cells[n - 1])] = n - 1;
  const double eps = 1e-12 * std::max(1.0, prefix_.back());
  int best_i = -1;
  int best_j = -1;
  for (int i = 0; i + 2 < n && best_i < 0; ++i) {
    for (int j = std::min(n - 1, i + line_window_); j > i + 1 && best_i < 0; --j) {
      if (moves_between(path.cells[i], path.cells[j]) >= j - i) continue;  // already straight
      const double budget = prefix_[static_cast<std::size_t>(j)] - prefix_[static_cast<std::size_t>(i)] - eps;
      for (const double nudge : {1e-6, -1e-6}) {
        if (line_cost(path.cells[i], path.cells[j], nudge, budget, line_) < budget) {
          best_i = i;
          best_j = j;
          break;
        }
      }
    }
  }
  for (const int c : path.cells) pos_[static_cast<std::size_t>(c)] = -1;
  if (best_i < 0) return false;
  scratch_.cells.assign(path.cells.begin(), path.cells.begin() + best_i);
  scratch_.cells.insert(scratch_.cells.end(), line_.begin(), line_.end() - 1);
  scratch_.cells.insert(scratch_.cells.end(), path.cells.begin() + best_j, path.cells.end());
  path.cells.swap(scratch_.cells);
  rebuild_dirs(path);
  return true;
}

bool LocalSearch::improve(AntPath& path) {
  bool improved = false;
  for (int round = 0; round < 64 && shortcut_lines(path); ++round) improved = true;
  const std::size_t max_passes = path.cells.size() + 8;  // each pass strictly lowers F
  for (std::size_t pass = 0; pass < max_passes; ++pass) {
    const std::size_t n = path.cells.size();
    prefix_.assign(1, 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      prefix_.push_back(prefix_.back() +
                        graph_.move_cost[static_cast<std::size_t>(path.cells[k] * graph_.dirs + path.dirs[k])]);
      pos_[static_cast<std::size_t>(path.cells[k])] = static_cast<int>(k);
    }
    pos_[static_cast<std::size_t>(path.cells[n - 1])] = static_cast<int>(n - 1);
    // Savings below this are rounding, not improvement.
    const double eps = 1e-12 * std::max(1.0, prefix_.back());
    Best best;
    int from = -1;
    std::array<int, 8> stack{};
    for (std::size_t i = 0; i + 1 < n; ++i) {
      best.saving = eps;
      best.to = -1;
      search(static_cast<int>(i), path.cells[i], 0, 0.0, stack, best);
      if (best.to >= 0) {
        from = static_cast<int>(i);
        break;
      }
    }
    for (const int c : path.cells) pos_[static_cast<std::size_t>(c)] = -1;
    if (from < 0) break;

    scratch_.cells.assign(path.cells.begin(), path.cells.begin() + from + 1);
    scratch_.cells.insert(scratch_.cells.end(), best.cells.begin(), best.cells.begin() + best.len);
    scratch_.cells.insert(scratch_.cells.end(), path.cells.begin() + best.to, path.cells.end());
    scratch_.dirs.clear();
    for (std::size_t k = 0; k + 1 < scratch_.cells.size(); ++k) {
      const int d = graph_.direction(scratch_.cells[k], scratch_.cells[k + 1]);
      assert(d >= 0);
      scratch_.dirs.push_back(static_cast<std::uint8_t>(d));
    }
    path.cells.swap(scratch_.cells);
    path.dirs.swap(scratch_.dirs);
    improved = true;
    if (pass + 1 == max_passes || (pass & 3) == 3) {
      while (shortcut_lines(path)) {
      }
    }
  }
  path.cost = path_cost(graph_, path);
  return improved;
}

bool LocalSearch::straighten(AntPath& path) {
  bool changed = false;
  const int dirs = graph_.dirs;
  for (int round = 0; round < 256; ++round) {
    const int n = static_cast<int>(path.cells.size());
    if (n < 3) break;
    prefix_.assign(1, 0.0);
    for (int k = 0; k + 1 < n; ++k) {
      prefix_.push_back(prefix_.back() + graph_.move_cost[static_cast<std::size_t>(path.cells[k] * dirs + path.dirs[k])]);
      pos_[static_cast<std::size_t>(path.cells[k])] = k;
    }
    pos_[static_cast<std::size_t>(path.cells[n - 1])] = n - 1;
    const double eps = 1e-12 * std::max(1.0, prefix_.back());
    const double tie = 1e-13 * std::max(1.0, prefix_.back());
    // Turns change only around the stretch: compare the moves into p[i] .. out of p[j] before
    // and after replacing p[i] .. p[j] by way_.
    const auto fewer_turns = [&](int i, int j) {
      const auto count = [](int prev, int d, int& t) {
        if (prev >= 0 && d != prev) ++t;
        return d;
      };
      int before = 0;
      int after = 0;
      int prev = i > 0 ? path.dirs[static_cast<std::size_t>(i - 1)] : -1;
      for (int k = i; k < j; ++k) prev = count(prev, path.dirs[static_cast<std::size_t>(k)], before);
      if (j + 1 < n) count(prev, path.dirs[static_cast<std::size_t>(j)], before);
      prev = i > 0 ? path.dirs[static_cast<std::size_t>(i - 1)] : -1;
      for (std::size_t k = 0; k + 1 < way_.size(); ++k) prev = count(prev, graph_.direction(way_[k], way_[k + 1]), after);
      if (j + 1 < n) count(prev, path.dirs[static_cast<std::size_t>(j)], after);
      return after < before;
    };
    bool found = false;
    for (int i = 0; i + 2 < n && !found; ++i) {
      for (int a = 0; a < dirs && !found; ++a) {
        // Straight on in a for k moves (k = 0: no first leg), then straight in b to a path cell.
        int corner = path.cells[i];
        double cost_a = 0.0;
        for (int k = 0; k <= span_ && !found; ++k) {
          if (k > 0) {
            const auto ka = static_cast<std::size_t>(corner * dirs + a);
            const int next = graph_.neighbor[ka];
            if (next < 0 || pos_[static_cast<std::size_t>(next)] >= 0) break;  // wall, or back on the path
            cost_a += graph_.move_cost[ka];
            corner = next;
          }
          for (int b = 0; b < dirs && !found; ++b) {
            if (k > 0 && (b == a || b == (a + dirs / 2) % dirs)) continue;  // the first leg, longer or retraced
            int cell = corner;
            double cost = cost_a;
            for (int m = 1; k + m <= span_; ++m) {
              const auto kb = static_cast<std::size_t>(cell * dirs + b);
              const int next = graph_.neighbor[kb];
              if (next < 0) break;
              cost += graph_.move_cost[kb];
              const int j = pos_[static_cast<std::size_t>(next)];
              if (j >= 0) {
                // Back on the path at p[j]: a replacement of p[i] .. p[j] when j is ahead, within
                // the span, and not the same moves.
                if (j > i + 1 && j - i <= span_) {
                  const double old_cost = prefix_[static_cast<std::size_t>(j)] - prefix_[static_cast<std::size_t>(i)];
                  if (cost <= old_cost + tie) {
                    way_.clear();
                    int c = path.cells[i];
                    way_.push_back(c);
                    for (int s = 0; s < k; ++s) way_.push_back(c = graph_.neighbor[static_cast<std::size_t>(c * dirs + a)]);
                    for (int s = 0; s < m; ++s) way_.push_back(c = graph_.neighbor[static_cast<std::size_t>(c * dirs + b)]);
                    const bool cheaper = cost < old_cost - eps;
                    if (cheaper || fewer_turns(i, j)) found = true;
                    if (found) {
                      scratch_.cells.assign(path.cells.begin(), path.cells.begin() + i);
                      scratch_.cells.insert(scratch_.cells.end(), way_.begin(), way_.end() - 1);
                      scratch_.cells.insert(scratch_.cells.end(), path.cells.begin() + j, path.cells.end());
                    }
                  }
                }
                break;  // a path cell ends the leg either way
              }
              cell = next;
            }
          }
        }
      }
    }
    for (const int c : path.cells) pos_[static_cast<std::size_t>(c)] = -1;
    if (!found) break;
    path.cells.swap(scratch_.cells);
    rebuild_dirs(path);
    changed = true;
  }
  path.cost = path_cost(graph_, path);
  return changed;
}

Plan run_colony(Colony& colony, const Bounds& bounds, std::uint64_t seed, int iterations,
                const ProgressFn& progress, std::chrono::steady_clock::time_point t0,
                void (*improve)(void*, AntPath&),
                void (*update)(void*, int, int, const AntPath&, const AntPath&, bool), void* policy,
                std::optional<double> optimum, std::optional<int> optimum_turns) {
  Plan plan;
  plan.optimum_cost = optimum;
  plan.optimum_turns = optimum_turns;
  const ColonyGraph& graph = colony.graph();
  AntPath best;
  AntPath iteration_best;
  best.reserve(graph.free_count + 1);
  iteration_best.reserve(graph.free_count + 1);
  plan.convergence.reserve(static_cast<std::size_t>(iterations));
  plan.iteration_best.reserve(static_cast<std::size_t>(iterations));
  const StopCheck stop(bounds);
  Status why = Status::ok;
  for (int it = 1; it <= iterations; ++it) {
    why = stop.poll();
    if (why != Status::ok) break;
    why = colony.walk_all(seed, it, stop);
    if (why != Status::ok) break;  // the interrupted iteration counts for nothing
    plan.walks += colony.ants();
    plan.failed_walks += colony.failed();
    iteration_best.assign(colony.iteration_best());
    plan.iteration_best.push_back(iteration_best.cost);
    if (iteration_best.valid()) improve(policy, iteration_best);
    bool improved = false;
    if (iteration_best.valid()) {
      if (!best.valid()) {
        improved = true;
      } else if (colony.prefer_fewer_turns() && same_cost(iteration_best.cost, best.cost)) {
        improved = path_turns(iteration_best) < path_turns(best);
      } else {
        improved = iteration_best.cost < best.cost;
      }
    }
    if (improved) {
      best.assign(iteration_best);
      plan.best_iteration = it;
    }
    update(policy, it, iterations, iteration_best, best, improved);
    plan.iterations = it;
    plan.convergence.push_back(best.cost);
    if (progress) progress(Progress{it, iterations, best.cost});
    if (colony.settings().stop_after_stagnant > 0 && best.valid() &&
        it - plan.best_iteration >= colony.settings().stop_after_stagnant) {
      plan.converged = true;
      break;
    }
  }

  if (best.valid()) {
    const Grid& grid = graph.map->grid();
    plan.cells.reserve(best.cells.size());
    for (const int c : best.cells) plan.cells.push_back(grid.cell(c));
    plan.cost = best.cost;
  }
  const std::string done = " after " + std::to_string(plan.iterations) + " iterations";
  if (why == Status::cancelled) {
    plan.status = why;
    plan.message = "cancelled" + done;
  } else if (why == Status::deadline_exceeded) {
    plan.status = why;
    plan.message = "deadline passed" + done;
  } else if (best.valid()) {
    plan.status = Status::ok;  // certified or not: Plan::gap_pct() says which
  } else {
    plan.status = Status::no_path;
    plan.message = "no ant reached the goal in " + std::to_string(plan.iterations) + " iterations";
  }
  plan.runtime_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

namespace {

bool precheck_answer(const Problem& problem, const Bounds& bounds, const Result<void>& config,
                     Plan& plan) {
  if (!config.ok()) {
    plan.status = Status::invalid_request;
    plan.message = "config: " + config.error().to_string();
    return true;
  }
  if (const Result<void> ok = check_problem(problem); !ok.ok()) {
    plan.status = Status::invalid_request;
    plan.message = ok.error().to_string();
    return true;
  }
  if (bounds.max_iterations < 1) {
    plan.status = Status::invalid_request;
    plan.message = "bounds.max_iterations must be >= 1, got " + std::to_string(bounds.max_iterations);
    return true;
  }
  if (problem.start == problem.goal) {
    plan.status = Status::ok;
    plan.cells = {problem.start};
    plan.cost = 0.0;
    return true;
  }
  // A flood fill, not a cost search: without it every ant of every iteration would explore
  // the whole component before failing.
  if (!problem.map->reachable(problem.start, problem.goal)) {
    plan.status = Status::no_path;
    plan.message = "the goal cannot be reached from the start";
    return true;
  }
  return false;
}

}  // namespace

bool precheck(const Problem& problem, const Bounds& bounds, const Result<void>& config,
              std::chrono::steady_clock::time_point t0, Plan& plan) {
  if (!precheck_answer(problem, bounds, config, plan)) return false;
  plan.runtime_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.dot(ab);
  if (len2 <= 0.0) return distance(p, a);
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return distance(p, a + ab * t);
}

int choose_threads(int max_threads, long long min_work, int ants, int free_cells) {
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  int threads = std::min({max_threads, hardware, ants});
  if (static_cast<long long>(ants) * free_cells < min_work) threads = 1;
  return std::max(1, threads);
}

}  // namespace hexnav::planner::detail
