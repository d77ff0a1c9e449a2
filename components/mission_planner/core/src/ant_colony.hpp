#pragma once

// Machinery shared by the ant colonies (ICACO, CACO): the cell graph, per-ant RNG, the walk
// with tabu and dead-end backtracking, pheromone on undirected edges, a small worker pool,
// the iteration driver and ICACO's local improvement. Internal to the mission planner.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "hexnav/common/rng.hpp"
#include "hexnav/mission_planner/plan.hpp"

namespace hexnav::planner::detail {

// The random stream of one ant in one iteration: a pure function of (seed, iteration, ant), so
// it does not matter which thread walks the ant.
Rng ant_rng(std::uint64_t seed, int iteration, int ant);

// The cells of a Problem as flat arrays: neighbours, undirected edge ids, move costs.
struct ColonyGraph {
  explicit ColonyGraph(const Problem& problem);

  const Map* map = nullptr;
  int cells = 0;
  int dirs = 0;
  int turn_classes = 0;  // dirs / 2 + 1: turn angle = class * (360 deg / dirs)
  int edge_count = 0;
  int free_count = 0;
  int start = 0;
  int goal = 0;
  std::vector<int> neighbor;             // [cell * dirs + dir], -1 when Map::step refuses
  std::vector<int> edge;                 // [cell * dirs + dir] -> undirected edge id, -1
  std::vector<double> move_cost;         // [cell * dirs + dir] EdgeCosts (F of the move)
  std::vector<double> move_length_km;    // [cell * dirs + dir]
  std::array<std::array<std::uint8_t, Grid::kMaxDirections>, Grid::kMaxDirections + 1>
      turn_class{};  // [previous dir + 1][dir]; previous dir -1 (no heading yet) is class 0

  int direction(int from, int to) const;  // -1 when not adjacent
  // A walk cap that never binds: each cell is entered at most once and left backwards at most once.
  int uncapped_walk() const { return 2 * free_count + 2; }
  double turn_angle_rad(int turn_class_index) const;
};

// A walk: cells (indices) from start and the direction of each move (dirs.size() ==
// cells.size() - 1). Capacity is reserved up front so walks never allocate.
struct AntPath {
  std::vector<int> cells;
  std::vector<std::uint8_t> dirs;
  double cost = std::numeric_limits<double>::infinity();  // F, summed along the path in order
  int ant = -1;

  void reserve(int n) {
    cells.reserve(static_cast<std::size_t>(n));
    dirs.reserve(static_cast<std::size_t>(n));
  }
  bool valid() const { return cost < std::numeric_limits<double>::infinity(); }
  void assign(const AntPath& o) {  // copy without giving up the reserved capacity
    cells.assign(o.cells.begin(), o.cells.end());
    dirs.assign(o.dirs.begin(), o.dirs.end());
    cost = o.cost;
    ant = o.ant;
  }
};

double path_cost(const ColonyGraph& graph, const AntPath& path);

// The fewest-length way from every cell to the goal over the graph's moves, in spacings (a
// Dijkstra on move lengths only, from the goal: it knows the walls, never the threat cost),
// +inf where the goal cannot be reached. On a hex grid every move is one spacing: a
// breadth-first search.
std::vector<double> length_to_goal(const ColonyGraph& graph);
// Direction changes along a path.
int path_turns(const AntPath& path);
double path_length_km(const ColonyGraph& graph, const AntPath& path);

// Persistent threads for one plan() call: run(f) calls f(0) on the caller and f(i) on every
// worker i that wakes up while the caller is still in f(0), and returns when all of those have
// finished. A worker that wakes late skips that run, so the caller never waits for a thread the
// machine has not scheduled yet (on a loaded or virtualised machine that wait was up to a
// scheduler tick per run, 10x the work itself): f must share its work dynamically (walk_all's
// ants are taken in chunks from a shared counter), not by thread index. Workers spin briefly,
// then sleep on a futex (std::atomic::wait), so a 100-iteration plan creates its threads once.
class WorkerPool {
 public:
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  template <typename F>
  void run(F& f) {
    run_impl([](void* ctx, int index) { (*static_cast<F*>(ctx))(index); }, &f);
  }

  // Runs so far, and the worker calls they had in all (for the tests: how often workers joined).
  std::uint64_t runs() const { return runs_; }
  std::uint64_t joined() const { return joined_.load(std::memory_order_relaxed); }

 private:
  using Job = void (*)(void*, int);
  void run_impl(Job job, void* ctx);
  void worker_main(int index);

  // gate_: bit 31 open (workers may join), bits 16..30 the run's tag (its epoch's low 15 bits),
  // bits 0..15 the workers inside the run.
  static constexpr std::uint32_t kOpen = 1u << 31;
  static constexpr std::uint32_t kCountMask = 0xffffu;
  static std::uint32_t tag_of(std::uint32_t epoch) { return (epoch & 0x7fffu) << 16; }

  std::vector<std::thread> threads_;
  std::atomic<std::uint32_t> epoch_{0};  // bumped once per run: wakes the workers
  std::atomic<std::uint32_t> gate_{0};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> joined_{0};
  std::uint64_t runs_ = 0;
  Job job_ = nullptr;
  void* ctx_ = nullptr;
};

struct ColonySettings {
  int ants = 1;
  int threads = 1;
  int walk_step_cap = 0;  // moves (forward and back) per walk
  bool keep_all_paths = false;  // CACO: every ant deposits, so every path is kept
  double alpha = 1.0;
  bool backtrack = true;  // a dead end: step back (true) or the ant dies there (false)
  // Of two paths of equal F (1e-12 relative) the one with fewer turns is the better
  // (IcacoConfig::prefer_fewer_turns); else the lower ant index.
  bool prefer_fewer_turns = false;
  // The run ends once this many iterations in a row have not improved the global best (the
  // colony has converged; IcacoConfig::stop_after_stagnant_iterations). 0: every iteration runs.
  int stop_after_stagnant = 0;
};
class LocalSearch;

// Polls the bounds; safe to call from any thread.
class StopCheck {
 public:
  explicit StopCheck(const Bounds& bounds) : bounds_(bounds) {}
  // Status::ok while the plan may go on.
  Status poll() const {
    if (bounds_.cancel != nullptr && bounds_.cancel->load(std::memory_order_relaxed)) return Status::cancelled;
    if (bounds_.deadline && std::chrono::steady_clock::now() >= *bounds_.deadline) return Status::deadline_exceeded;
    return Status::ok;
  }

 private:
  const Bounds& bounds_;
};

// Ants, pheromone and walks. weight[(cell * dirs + dir) * classes + turn_class] is the static
// part of the transition weight (eta^beta, times phi for ICACO), scaled per cell; classes is
// graph.turn_classes when it depends on the turn (ICACO's eq. 9), else 1 (a 1/turn_classes
// table: fewer cache lines and, at 100x100, megabytes fewer pages to fault in per plan).
class Colony {
 public:
  Colony(const ColonyGraph& graph, const ColonySettings& settings, std::vector<double> weight);

  const ColonyGraph& graph() const { return graph_; }
  int ants() const { return settings_.ants; }
  int walk_step_cap() const { return settings_.walk_step_cap; }
  // Between iterations only (walks read it).
  void set_walk_step_cap(int cap) { settings_.walk_step_cap = cap; }
  int threads() const { return pool_.size(); }
  bool prefer_fewer_turns() const { return settings_.prefer_fewer_turns; }
  const ColonySettings& settings() const { return settings_; }

  // Pheromone. tau_alpha (tau^alpha per edge) is kept in step, so walks only look it up.
  void set_all(double tau);
  void evaporate(double keep);  // tau *= keep
  void deposit(const AntPath& path, double amount);
  void clamp(double lo, double hi);
  const std::vector<double>& tau() const { return tau_; }

  // Walks every ant of one iteration. Returns the reason to stop when the bounds stopped it
  // part way (the iteration is then void), Status::ok otherwise.
  Status walk_all(std::uint64_t seed, int iteration, const StopCheck& stop);
  const AntPath& iteration_best() const { return iteration_best_; }
  const AntPath& ant_path(int ant) const { return paths_[static_cast<std::size_t>(ant)]; }
  int arrived() const { return arrived_; }
  int failed() const { return failed_; }

 private:
  struct Scratch {
    std::vector<std::uint32_t> mark;  // == stamp: on this walk's path or dead for it
    std::uint32_t stamp = 0;
    AntPath path;
    AntPath best;
    int arrived = 0;
    int failed = 0;
  };
  bool walk(int ant, Rng& rng, Scratch& s) const;
  double pow_alpha(double tau) const;

  const ColonyGraph& graph_;
  ColonySettings settings_;
  // The walk's compact adjacency: graph.neighbor with -1 (no move) replaced by a sentinel
  // cell (index graph.cells) whose mark always reads "visited", so the candidate test is one
  // load and no branch; goal_dir_[cell] is the move into the goal from a cell next to it, or -1.
  std::vector<int> adj_;
  std::vector<std::int8_t> goal_dir_;
  std::vector<double> weight_;
  int classes_ = 1;  // turn classes in weight_ and product_: graph.turn_classes or 1
  std::vector<double> tau_;
  std::vector<double> tau_alpha_;
  // tau^alpha * weight per (cell, dir, turn class), refreshed once per iteration before the
  // walks: the inner loop then makes one lookup per candidate instead of two.
  std::vector<double> product_;
  std::vector<Scratch> scratch_;
  std::vector<AntPath> paths_;  // per ant, when keep_all_paths
  AntPath iteration_best_;
  int arrived_ = 0;
  int failed_ = 0;
  std::atomic<int> next_ant_{0};
  std::atomic<int> abort_{0};  // a Status, non-zero when the bounds stopped the iteration
  WorkerPool pool_;
};

// Improves a path by replacing any stretch of it of at most `span` moves with a cheaper
// detour of at most `depth` moves through cells off the path, or with the straight grid line
// between the stretch's ends (first improvement, repeated until none is left). A bounded neighbourhood search in
// the spirit of 2-opt and string pulling, not a shortest-path search.
class LocalSearch {
 public:
  // depth: longest detour in moves; line_window: longest stretch (in path cells) that the
  // straight-line shortcut tries to replace; span: no stretch replaced is longer than this
  // many moves of the path (docs/model.md: at most 10).
  LocalSearch(const ColonyGraph& graph, int depth, int line_window, int span);
  // Returns true when the path got cheaper; path.cost is recomputed.
  bool improve(AntPath& path);
  // Replaces a stretch of at most `span` moves by a way of at most one turn (straight on in one
  // direction, then straight in another) through cells off the path when that is cheaper, or
  // as cheap (1e-12 relative) with fewer turns on the whole path; repeated while one is found.
  // Returns true when the path changed; path.cost is recomputed.
  bool straighten(AntPath& path);

 private:
  struct Best {
    double saving = 0.0;
    int to = -1;
    int len = 0;
    std::array<int, 8> cells{};
  };
  void search(int from_pos, int cell, int len, double acc, std::array<int, 8>& stack, Best& best);
  // Replaces a stretch p[i] .. p[j] by the grid line between its ends (Red Blob Games' line
  // drawing) when that line is free, off the path and cheaper: it straightens long stretches
  // that run on the wrong lattice line, which no short detour can fix.
  bool shortcut_lines(AntPath& path);
  // F of the line from -> to (cells into out), +inf when blocked, revisiting or over budget.
  double line_cost(int from, int to, double nudge, double budget, std::vector<int>& out) const;
  void rebuild_dirs(AntPath& path) const;
  int moves_between(int a, int b) const;  // fewest moves between two cells on an open grid

  const ColonyGraph& graph_;
  int depth_;
  int line_window_;
  int span_;
  std::vector<int> pos_;  // index of a cell on the path, or -1
  std::vector<double> prefix_;
  AntPath scratch_;
  std::vector<int> line_;
  std::vector<int> way_;
};

// The iteration loop every colony shares: walks, the algorithm's hooks, best tracking,
// convergence, progress and bounds. Policy provides:
//   void improve(AntPath& iteration_best)         (may do nothing)
//   void update(int iteration, int iterations, const AntPath& iteration_best,
//               const AntPath& global_best, bool global_improved)
// optimum: the exact optimum F when known (Plan::optimum_cost: it certifies the plan and
// never ends or steers the run), else nullopt. optimum_turns: the fewest turns of an optimal
// path, likewise only reported.
// The global best changes to an iteration best that is cheaper, or, with
// prefer_fewer_turns, as cheap (1e-12 relative) with fewer turns.
Plan run_colony(Colony& colony, const Bounds& bounds, std::uint64_t seed, int iterations,
                const ProgressFn& progress, std::chrono::steady_clock::time_point t0,
                void (*improve)(void*, AntPath&),
                void (*update)(void*, int, int, const AntPath&, const AntPath&, bool), void* policy,
                std::optional<double> optimum, std::optional<int> optimum_turns);

template <typename Policy>
Plan run_colony(Colony& colony, const Bounds& bounds, std::uint64_t seed, int iterations,
                const ProgressFn& progress, std::chrono::steady_clock::time_point t0, Policy& policy,
                std::optional<double> optimum = std::nullopt, std::optional<int> optimum_turns = std::nullopt) {
  return run_colony(
      colony, bounds, seed, iterations, progress, t0,
      [](void* p, AntPath& ib) { static_cast<Policy*>(p)->improve(ib); },
      [](void* p, int it, int n, const AntPath& ib, const AntPath& gb, bool improved) {
        static_cast<Policy*>(p)->update(it, n, ib, gb, improved);
      },
      &policy, optimum, optimum_turns);
}

// True when cost is the optimum within 1e-9 relative (the hit criterion of the docs).
inline bool at_optimum(double cost, double optimum) { return cost <= optimum + kCostTieTolerance * std::abs(optimum); }

// Checks shared by both colonies before any work: the problem, the bounds, trivial and
// unreachable goals. Returns true (and fills plan) when the answer is already known.
// plan.runtime_ms is measured from t0.
bool precheck(const Problem& problem, const Bounds& bounds, const Result<void>& config,
              std::chrono::steady_clock::time_point t0, Plan& plan);

// Fewest moves between two cells on the grid with no obstacles (hex: cube distance;
// square8: Chebyshev distance).
int open_grid_moves(const Grid& grid, Cell a, Cell b);

// Distance from p to segment [a, b].
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);

// Threads to use: 1 unless the work (ants x free cells) is large enough to repay the
// synchronisation, and never more than the machine has.
int choose_threads(int max_threads, long long min_work, int ants, int free_cells);

}  // namespace hexnav::planner::detail
