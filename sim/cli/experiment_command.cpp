#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/viz/chart_svg.hpp"
#include "hexnav/viz/map_svg.hpp"
#include "hexnav/viz/svg.hpp"
#include "report.hpp"
#include "support.hpp"
#include "table4.hpp"

#ifndef HEXNAV_SCENARIO_DIR
#define HEXNAV_SCENARIO_DIR "sim/scenarios"
#endif

namespace hexnav::cli {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct ExperimentOptions {
  std::string name;
  std::string out = "out/experiments";
  int runs = 30;
  std::uint64_t seed = 1;
  std::string scenarios;  // empty: ./sim/scenarios if present, else the source tree's
  int jobs = 0;           // 0: all cores
};

// A scenario file that does not load; reported as FILE:LINE: what, exit 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string spec_key(const PlannerSpec& s) {
  const auto opt = [](const std::optional<double>& v) { return v ? viz::format_number(*v, 6) : std::string("-"); };
  return std::string(to_string(s.algo)) + "/" + std::string(to_string(s.preset)) + "/" + opt(s.alpha) + "/" +
         opt(s.beta) + "/" + opt(s.rho) + "/" + (s.ants ? std::to_string(*s.ants) : "-") + "/" +
         std::to_string(s.iterations);
}

// Scenarios, exact optima and runs, each computed once per process: `all` shares the runs of
// table3 and convergence (same settings, same seeds).
class Context {
 public:
  explicit Context(const ExperimentOptions& o) : o_(o) {
    if (!o.scenarios.empty()) {
      dir_ = o.scenarios;
    } else if (std::filesystem::is_directory("sim/scenarios")) {
      dir_ = "sim/scenarios";
    } else {
      dir_ = HEXNAV_SCENARIO_DIR;
    }
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    workers_ = o.jobs > 0 ? o.jobs : static_cast<int>(hw);
  }

  const ExperimentOptions& options() const { return o_; }
  const std::filesystem::path& scenario_dir() const { return dir_; }
  const std::filesystem::path& out_dir() const { return out_; }
  int workers() const { return workers_; }
  ProgressLine& progress() { return progress_; }

  const LoadedScenario& scenario(const std::string& name) {
    auto it = scenarios_.find(name);
    if (it != scenarios_.end()) return *it->second;
    auto s = load(dir_ / (name + ".yaml"));
    if (!s) throw InputError(s.error().to_string());
    return *scenarios_.emplace(name, std::move(s).value()).first->second;
  }

  const RunResult& optimum(const std::string& name) {
    auto it = optima_.find(name);
    if (it != optima_.end()) return it->second;
    const LoadedScenario& s = scenario(name);
    planner::Plan p = planner::plan_exact(s.problem(), {});
    if (p.cells.empty()) throw InputError(name + ": the exact planner found no path: " + p.message);
    return optima_.emplace(name, evaluate(s, 0, std::move(p))).first->second;
  }

  const std::vector<RunResult>& runs(const std::string& name, const PlannerSpec& spec, const std::string& label) {
    const std::string key = name + "|" + spec_key(spec);
    auto it = runs_.find(key);
    if (it != runs_.end()) return it->second;
    const LoadedScenario& s = scenario(name);
    const int n = o_.runs;
    progress_.update(label + ": run 0/" + std::to_string(n), true);
    auto results = run_many(spec, s, o_.seed, n, workers_, [&](int done, const RunResult&) {
      progress_.update(label + ": run " + std::to_string(done) + "/" + std::to_string(n), done == n);
    });
    return runs_.emplace(key, std::move(results)).first->second;
  }

  void write(const std::string& file, const std::string& content) {
    const auto w = write_file_atomic(out_ / file, content);
    if (!w) throw InputError(w.error().to_string());
  }

  void set_out(std::filesystem::path p) { out_ = std::move(p); }

 private:
  ExperimentOptions o_;
  std::filesystem::path dir_;
  std::filesystem::path out_;
  int workers_ = 1;
  ProgressLine progress_;
  std::map<std::string, std::unique_ptr<LoadedScenario>> scenarios_;
  std::map<std::string, RunResult> optima_;
  std::map<std::string, std::vector<RunResult>> runs_;
};

PlannerSpec caco_spec() {
  PlannerSpec s;
  s.algo = Algo::caco;
  s.preset = Preset::paper;
  return s;
}

PlannerSpec icaco_spec(Preset preset) {
  PlannerSpec s;
  s.algo = Algo::icaco;
  s.preset = preset;
  return s;
}

std::string algo_label(const PlannerSpec& s) {
  if (s.algo == Algo::icaco) return s.preset == Preset::paper ? "ICACO (paper preset)" : "ICACO (default preset)";
  return algo_title(s.algo);
}

const RunResult* run_with_seed(const std::vector<RunResult>& runs, std::uint64_t seed) {
  for (const RunResult& r : runs) {
    if (r.seed == seed) return &r;
  }
  return nullptr;
}

// 1-based iteration at which a curve first equals its last value (within 1e-9 relative).
int first_reaching_final(const std::vector<double>& curve) {
  if (curve.empty() || !std::isfinite(curve.back())) return 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    if (hits_optimum(curve[i], curve.back())) return static_cast<int>(i) + 1;
  }
  return static_cast<int>(curve.size());
}

std::string settings_line(const Context& ctx) {
  const auto& o = ctx.options();
  return std::to_string(o.runs) + " runs per setting, seeds " + std::to_string(o.seed) + ".." +
         std::to_string(o.seed + static_cast<std::uint64_t>(o.runs) - 1) + ".";
}

std::string command_line(const Context& ctx, const std::string& name) {
  const auto& o = ctx.options();
  return "`hexnav experiment " + name + " --runs " + std::to_string(o.runs) + " --seed " + std::to_string(o.seed) + "`";
}

// ---- U-trap interior (Experiment 1) --------------------------------------------------------

double cross(Vec2 o, Vec2 a, Vec2 b) { return (a - o).cross(b - o); }

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (const Vec2& p : pts) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;  // counter-clockwise
}

bool strictly_inside(const std::vector<Vec2>& hull, Vec2 p, double eps) {
  if (hull.size() < 3) return false;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 a = hull[i];
    const Vec2 b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) <= eps * distance(a, b)) return false;
  }
  return true;
}

// The U-trap's interior: the free cells strictly inside the convex hull of one connected
// group of obstacle cells, for the group whose hull holds the most free cells (a U's pocket;
// a convex blob holds none). Empty when the map has no such pocket.
std::set<Cell> trap_interior(const Scenario& sc) {
  const Map& map = sc.map;
  const Grid& g = map.grid();
  std::vector<int> comp(static_cast<std::size_t>(g.cell_count()), -1);
  std::set<Cell> best;
  int next = 0;
  for (int i = 0; i < g.cell_count(); ++i) {
    if (map.is_free(i) || comp[static_cast<std::size_t>(i)] >= 0) continue;
    std::vector<int> stack{i};
    std::vector<Vec2> pts;
    comp[static_cast<std::size_t>(i)] = next;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      pts.push_back(g.center(g.cell(c)));
      for (int d = 0; d < g.direction_count(); ++d) {
        const auto n = g.neighbor(g.cell(c), d);
        if (!n || map.is_free(*n)) continue;
        const int ni = g.index(*n);
        if (comp[static_cast<std::size_t>(ni)] >= 0) continue;
        comp[static_cast<std::size_t>(ni)] = next;
        stack.push_back(ni);
      }
    }
    ++next;
    const std::vector<Vec2> hull = convex_hull(pts);
    std::set<Cell> inside;
    for (int k = 0; k < g.cell_count(); ++k) {
      if (map.is_free(k) && strictly_inside(hull, g.center(g.cell(k)), 1e-6 * g.spacing_m())) inside.insert(g.cell(k));
    }
    if (inside.size() > best.size()) best = std::move(inside);
  }
  return best;
}

bool enters(const std::vector<Cell>& cells, const std::set<Cell>& region) {
  return std::any_of(cells.begin(), cells.end(), [&](Cell c) { return region.count(c) > 0; });
}

// ---- grid: Experiment 1 / Fig. 5 ------------------------------------------------------------

std::string experiment_grid(Context& ctx) {
  const auto& o = ctx.options();
  const PlannerSpec spec = caco_spec();
  struct Case {
    std::string scenario;
    std::string grid;
    std::string paper_turns;
  };
  const std::vector<Case> cases{{"u-trap-20-square8", "rectangular (square8)", "10"}, {"u-trap-20", "hexagonal", "6"}};
  std::vector<std::vector<std::string>> rows;
  std::string pictures;
  for (const Case& c : cases) {
    const LoadedScenario& s = ctx.scenario(c.scenario);
    const auto& runs = ctx.runs(c.scenario, spec, "grid: " + c.scenario + " CACO");
    const RunResult& opt = ctx.optimum(c.scenario);
    const Summary sum = summarize(runs, opt.metrics.cost.cost);
    const std::set<Cell> trap = trap_interior(s.scenario());
    int escapes = 0;
    int min_turns = std::numeric_limits<int>::max();
    double length = 0.0;
    for (const RunResult& r : runs) {
      if (!r.has_path) continue;
      if (!trap.empty() && !enters(r.plan.cells, trap)) ++escapes;
      min_turns = std::min(min_turns, r.metrics.turns);
      length += r.metrics.cost.length_km;
    }
    const RunResult* first = run_with_seed(runs, o.seed);
    const bool have = first != nullptr && first->has_path;
    rows.push_back({c.grid + " `" + c.scenario + "`",
                    fixed(sum.mean_turns, 2),
                    have ? std::to_string(first->metrics.turns) : "-",
                    sum.with_path ? std::to_string(min_turns) : "-",
                    trap.empty() ? "n/a" : std::to_string(escapes) + "/" + std::to_string(sum.runs),
                    have ? (trap.empty() ? "n/a" : (enters(first->plan.cells, trap) ? "no" : "yes")) : "-",
                    fixed(sum.mean, 2),
                    sum.with_path ? fixed(length / sum.with_path, 2) : "-",
                    std::to_string(sum.with_path) + "/" + std::to_string(sum.runs),
                    fixed(opt.metrics.cost.cost, 2) + " (" + std::to_string(opt.metrics.turns) + " turns)",
                    c.paper_turns});

    viz::MapSvgOptions mo;
    mo.title = "Exp. 1: CACO on the " + c.grid + " grid, seed " + std::to_string(o.seed);
    if (have) {
      mo.paths.push_back({first->plan.cells,
                          "CACO seed " + std::to_string(o.seed) + ": F = " + fixed(first->metrics.cost.cost, 2) + ", " +
                              std::to_string(first->metrics.turns) + " turns",
                          "#D55E00", false, true, 3.0});
    }
    mo.paths.push_back({opt.plan.cells,
                        "exact optimum: F = " + fixed(opt.metrics.cost.cost, 2) + ", " +
                            std::to_string(opt.metrics.turns) + " turns",
                        "#0072B2", true, false, 2.0});
    if (!trap.empty()) {
      mo.cell_layers.push_back({std::vector<Cell>(trap.begin(), trap.end()), "U-trap interior", "#E69F00", 0.35});
    }
    const std::string file = "grid-" + c.scenario + ".svg";
    ctx.write(file, viz::render_map_svg(s.scenario(), mo));
    pictures += "![" + c.grid + "](" + file + ")\n";
  }
  std::string md = "# Experiment 1 (Fig. 5): rectangular vs hexagonal grid, CACO\n\n";
  md += "CACO with the paper's settings (alpha 1, beta 7, rho 0.3, Q 1, 50 ants, 100 iterations) on the same "
        "U-trap map as a square8 grid and a hex grid, both 1 km between adjacent cell centres. " +
        settings_line(ctx) + " " + command_line(ctx, "grid") + "\n\n";
  md += markdown_table({"grid", "mean turns", "turns (seed " + std::to_string(o.seed) + ")", "fewest turns",
                        "escapes the U-trap", "seed " + std::to_string(o.seed) + " escapes", "mean cost F",
                        "mean length km", "runs with a path", "exact optimum", "paper turns"},
                       rows);
  md += "\n*Escapes the U-trap*: the path visits none of the trap's interior cells, the free cells strictly inside "
        "the convex hull of the obstacle group whose hull holds the most free cells (the U's pocket). "
        "The paper reports one run per grid: 10 turns on the rectangular grid, which fails to avoid the trap, "
        "and 6 on the hexagonal grid, which avoids it.\n\n";
  md += pictures;
  return md;
}

// ---- params: Fig. 6 / Table 1 ----------------------------------------------------------------

constexpr const char* kParamsScenario = "terrain-20";

std::string experiment_params(Context& ctx) {
  const std::string sc = kParamsScenario;
  const RunResult& opt = ctx.optimum(sc);
  const double optimum = opt.metrics.cost.cost;
  // Table 1: the two parameters not studied stay at alpha 1, beta 7, rho 0.3; Q 1, phi 0.5,
  // psi 0.5, 55 ants, 100 iterations, on the paper preset (no extensions).
  PlannerSpec base = icaco_spec(Preset::paper);
  base.alpha = 1.0;
  base.beta = 7.0;
  base.rho = 0.3;
  base.ants = 55;
  struct Param {
    std::string name;
    std::vector<double> values;
    std::string paper_range;
  };
  const std::vector<Param> params{{"alpha", {0.5, 1, 1.5, 2, 3}, "[1, 2]"},
                                  {"beta", {3, 5, 7, 8, 10}, "[5, 8]"},
                                  {"rho", {0.1, 0.3, 0.5, 0.7, 0.9}, "[0.3, 0.6]"}};
  std::string md = "# Parameter study (Fig. 6, Table 1): ICACO on `" + sc + "`\n\n";
  md += "ICACO, paper preset, varying one of alpha, beta, rho with the others at Table 1's values (alpha 1, beta 7, "
        "rho 0.3, Q 1, phi 0.5, psi 0.5, 55 ants, 100 iterations). " +
        settings_line(ctx) + " Exact optimum F = " + fixed(optimum, 3) + ". " + command_line(ctx, "params") +
        "\n\n";
  md += "*Final mean cost*: mean over runs of the best cost after 100 iterations. *Reaches final*: the first "
        "iteration at which the mean best-so-far curve equals its final value. *Hit rate*: runs that found the "
        "exact optimum (1e-9 relative).\n";
  for (const Param& p : params) {
    std::vector<std::vector<std::string>> rows;
    std::vector<viz::Series> series;
    for (std::size_t i = 0; i < p.values.size(); ++i) {
      const double v = p.values[i];
      PlannerSpec spec = base;
      if (p.name == "alpha") spec.alpha = v;
      if (p.name == "beta") spec.beta = v;
      if (p.name == "rho") spec.rho = v;
      const std::string vs = viz::format_number(v, 2);
      const auto& runs = ctx.runs(sc, spec, "params: " + p.name + " = " + vs);
      const Summary sum = summarize(runs, optimum);
      const std::vector<double> curve = mean_convergence(runs);
      rows.push_back({p.name + " = " + vs, fixed(sum.mean, 3), fixed(sum.variance, 3),
                      std::to_string(first_reaching_final(curve)),
                      std::to_string(sum.optimum_hits) + "/" + std::to_string(sum.runs), fixed(sum.mean_gap_pct, 2),
                      fixed(sum.mean_turns, 2)});
      viz::Series s;
      s.label = p.name + " = " + vs;
      for (std::size_t k = 0; k < curve.size(); ++k) {
        s.x.push_back(static_cast<double>(k + 1));
        s.y.push_back(curve[k]);
      }
      series.push_back(std::move(s));
    }
    if (!series.empty() && !series.front().x.empty()) {
      viz::Series line;
      line.label = "exact optimum " + fixed(optimum, 2);
      line.x = {series.front().x.front(), series.front().x.back()};
      line.y = {optimum, optimum};
      line.color = "#777";
      line.dashed = true;
      line.width_px = 1.2;
      series.push_back(std::move(line));
    }
    viz::ChartOptions co;
    co.title = "ICACO on " + sc + ": mean best cost vs iteration, varying " + p.name;
    co.x_label = "iteration";
    co.y_label = "mean best-so-far cost F";
    const std::string file = "params-" + p.name + ".svg";
    ctx.write(file, viz::render_line_chart_svg(series, co));
    md += "\n## " + p.name + " (Fig. 6" + std::string(p.name == "alpha" ? "a" : p.name == "beta" ? "b" : "c") +
          "; paper: good in " + p.paper_range + ")\n\n";
    md += markdown_table({"value", "final mean cost", "variance", "reaches final at", "hit rate", "mean gap %", "mean turns"},
                         rows);
    md += "\n![" + p.name + "](" + file + ")\n";
  }
  return md;
}

// ---- table3 / convergence -------------------------------------------------------------------

struct MapCase {
  std::string scenario;
  std::string scale;
};
const std::vector<MapCase>& map_cases() {
  static const std::vector<MapCase> cases{{"terrain-20", "20 x 20"}, {"terrain-30", "30 x 30"}};
  return cases;
}

struct PaperRow {
  std::string mean, variance, hits, turns, converged;
};
PaperRow paper_numbers(const std::string& scenario, Algo algo) {
  const bool small = scenario == "terrain-20";
  if (algo == Algo::caco) return small ? PaperRow{"46.71", "31.07", "8", "6", "48.53"} : PaperRow{"88.27", "129.37", "1", "12", "85.95"};
  return small ? PaperRow{"42.54", "0", "30", "4", "44.53"} : PaperRow{"76.21", "0.84", "26", "6", "73.98"};
}

const std::vector<PlannerSpec>& compared_specs() {
  static const std::vector<PlannerSpec> specs{caco_spec(), icaco_spec(Preset::paper), icaco_spec(Preset::defaults)};
  return specs;
}

std::string experiment_table3(Context& ctx) {
  const auto& o = ctx.options();
  std::vector<std::vector<std::string>> rows;
  std::string pictures;
  for (const MapCase& m : map_cases()) {
    const LoadedScenario& s = ctx.scenario(m.scenario);
    const RunResult& opt = ctx.optimum(m.scenario);
    viz::MapSvgOptions mo;
    mo.title = "Table 3 / Fig. 7: " + m.scale + " (" + m.scenario + "), seed " + std::to_string(o.seed);
    static const std::vector<std::string> colors{"#0072B2", "#D55E00", "#009E73"};
    for (std::size_t i = 0; i < compared_specs().size(); ++i) {
      const PlannerSpec& spec = compared_specs()[i];
      const auto& runs = ctx.runs(m.scenario, spec, "table3: " + m.scenario + " " + algo_label(spec));
      const Summary sum = summarize(runs, opt.metrics.cost.cost);
      double runtime = 0.0;
      for (const RunResult& r : runs) runtime += r.plan.runtime_ms;
      const PaperRow p = paper_numbers(m.scenario, spec.algo);
      rows.push_back({m.scale + " `" + m.scenario + "`", algo_label(spec), fixed(sum.mean, 2) + " (" + p.mean + ")",
                      fixed(sum.variance, 2) + " (" + p.variance + ")",
                      std::to_string(sum.optimum_hits) + " (" + p.hits + ")", fixed(sum.mean_turns, 1) + " (" + p.turns + ")",
                      fixed(sum.mean_gap_pct, 2), std::to_string(sum.with_path) + "/" + std::to_string(sum.runs),
                      fixed(runs.empty() ? 0.0 : runtime / static_cast<double>(runs.size()), 1)});
      if (const RunResult* r = run_with_seed(runs, o.seed); r != nullptr && r->has_path) {
        mo.paths.push_back({r->plan.cells,
                            algo_label(spec) + ": F = " + fixed(r->metrics.cost.cost, 2) + ", " +
                                std::to_string(r->metrics.turns) + " turns",
                            colors[i], spec.algo == Algo::caco, spec.algo != Algo::caco, spec.algo == Algo::caco ? 2.0 : 3.0});
      }
    }
    rows.push_back({m.scale + " `" + m.scenario + "`", "exact optimum (Dijkstra)", fixed(opt.metrics.cost.cost, 2), "0",
                    "-", std::to_string(opt.metrics.turns), "0", "1/1", "-"});
    mo.paths.push_back({opt.plan.cells, "exact optimum: F = " + fixed(opt.metrics.cost.cost, 2), "#444", true, false, 1.5});
    const std::string file = "table3-" + m.scenario + ".svg";
    ctx.write(file, viz::render_map_svg(s.scenario(), mo));
    pictures += "![" + m.scenario + "](" + file + ")\n";
  }
  std::string md = "# Table 3: stability, CACO vs ICACO\n\n";
  md += "Each algorithm 100 iterations per run; CACO with the paper's settings (Table 1: alpha 1, beta 7, rho 0.3, "
        "Q 1, 50 ants), ICACO with the paper preset (Table 2: alpha 1.5, beta 7, rho 0.3, Q 1, phi 0.5, psi 0.5, "
        "free cells / 6 ants, no extensions) and with hexnav's default preset. " +
        settings_line(ctx) + " " + command_line(ctx, "table3") + "\n\n";
  md += "Paper's numbers in parentheses. Variance is the sample variance (n-1). *Optimum hits*: runs whose cost "
        "equals the exact optimum within 1e-9 relative (the paper counts hits of the best path it knew, which "
        "need not be the true optimum). *Gap*: mean of 100 (F - F*) / F*.\n\n";
  md += markdown_table({"scale", "algorithm", "mean", "variance", "optimum hits", "mean turns", "mean gap %",
                        "runs with a path", "mean runtime ms"},
                       rows);
  md += "\n" + pictures;
  return md;
}

std::string experiment_convergence(Context& ctx) {
  const auto& o = ctx.options();
  std::vector<std::vector<std::string>> rows;
  std::string pictures;
  for (const MapCase& m : map_cases()) {
    const RunResult& opt = ctx.optimum(m.scenario);
    std::vector<viz::Series> series;
    static const std::vector<std::string> colors{"#333333", "#0072B2", "#009E73"};
    for (std::size_t i = 0; i < compared_specs().size(); ++i) {
      const PlannerSpec& spec = compared_specs()[i];
      const auto& runs = ctx.runs(m.scenario, spec, "convergence: " + m.scenario + " " + algo_label(spec));
      const std::vector<double> curve = mean_convergence(runs);
      const RunResult* one = run_with_seed(runs, o.seed);
      const double one_final = one != nullptr && !one->plan.convergence.empty() ? one->plan.convergence.back() : kInf;
      int best_iter = 0;
      for (const RunResult& r : runs) best_iter += r.plan.best_iteration;
      const PaperRow p = paper_numbers(m.scenario, spec.algo);
      rows.push_back({m.scale + " `" + m.scenario + "`", algo_label(spec),
                      curve.empty() ? "-" : fixed(curve.back(), 2), std::isfinite(one_final) ? fixed(one_final, 2) : "-",
                      std::to_string(first_reaching_final(curve)),
                      fixed(runs.empty() ? 0.0 : best_iter / static_cast<double>(runs.size()), 1),
                      fixed(opt.metrics.cost.cost, 2), p.converged});
      viz::Series mean;
      mean.label = algo_label(spec) + ", mean";
      mean.color = colors[i];
      mean.dashed = spec.algo == Algo::caco;
      mean.width_px = 2.5;
      for (std::size_t k = 0; k < curve.size(); ++k) {
        mean.x.push_back(static_cast<double>(k + 1));
        mean.y.push_back(curve[k]);
      }
      series.push_back(std::move(mean));
      if (one != nullptr) {
        viz::Series s;
        s.label = algo_label(spec) + ", seed " + std::to_string(o.seed);
        s.color = colors[i];
        s.dashed = spec.algo == Algo::caco;
        s.width_px = 1.0;
        for (std::size_t k = 0; k < one->plan.convergence.size(); ++k) {
          s.x.push_back(static_cast<double>(k + 1));
          s.y.push_back(one->plan.convergence[k]);
        }
        series.push_back(std::move(s));
      }
    }
    if (!series.empty() && !series.front().x.empty()) {
      viz::Series line;
      line.label = "exact optimum " + fixed(opt.metrics.cost.cost, 2);
      line.x = {series.front().x.front(), series.front().x.back()};
      line.y = {opt.metrics.cost.cost, opt.metrics.cost.cost};
      line.color = "#D55E00";
      line.dashed = true;
      line.width_px = 1.0;
      series.push_back(std::move(line));
    }
    viz::ChartOptions co;
    co.title = "Fig. 9: convergence on " + m.scale + " (" + m.scenario + ")";
    co.x_label = "iteration";
    co.y_label = "best-so-far cost F";
    co.width_px = 860;
    co.height_px = 480;
    const std::string file = "convergence-" + m.scenario + ".svg";
    ctx.write(file, viz::render_line_chart_svg(series, co));
    pictures += "![" + m.scenario + "](" + file + ")\n";
  }
  std::string md = "# Fig. 9: convergence, CACO vs ICACO\n\n";
  md += "Best-so-far cost after each of 100 iterations: the mean over runs and the curve of seed " +
        std::to_string(o.seed) + ". Same settings and runs as Table 3. " + settings_line(ctx) + " " +
        command_line(ctx, "convergence") + "\n\n";
  md += "*Reaches final*: the first iteration at which the mean curve equals its final value. The paper's converged "
        "costs are of one run each.\n\n";
  md += markdown_table({"scale", "algorithm", "mean converged cost", "seed " + std::to_string(o.seed) + " converged",
                        "mean reaches final at", "mean best iteration", "exact optimum", "paper converged"},
                       rows);
  md += "\n" + pictures;
  return md;
}

std::string experiment_table4(Context& ctx) {
  auto md = cli::experiment_table4(ctx.scenario_dir(), ctx.out_dir(), ctx.options().seed, ctx.workers(),
                                   [&](const std::string& text) { ctx.progress().update(text); });
  if (!md) throw InputError(md.error().to_string());
  return *md;
}

int run_experiment(const ExperimentOptions& o) {
  Context ctx(o);
  const std::filesystem::path out = o.out.empty() ? std::filesystem::path(".") : std::filesystem::path(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    std::fprintf(stderr, "%s: cannot create the output directory: %s\n", out.string().c_str(), ec.message().c_str());
    return kExitBadInput;
  }
  ctx.set_out(out);
  const std::vector<std::pair<std::string, std::string (*)(Context&)>> all{
      {"grid", experiment_grid}, {"params", experiment_params}, {"table3", experiment_table3},
      {"convergence", experiment_convergence}, {"table4", experiment_table4}};
  try {
    for (const auto& [name, fn] : all) {
      if (o.name != "all" && o.name != name) continue;
      const std::string md = fn(ctx);
      ctx.progress().clear();
      ctx.write(name + ".md", md);
      std::fputs(md.c_str(), stdout);
      std::fputs("\n", stdout);
      std::fflush(stdout);
    }
  } catch (const InputError& e) {
    ctx.progress().clear();
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

Command add_experiment_command(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* sub = app.add_subcommand("experiment", "Reproduce the paper's experiments (docs/experiments.md)");
  sub->add_option("NAME", o->name, "grid | params | table3 | convergence | table4 | all")
      ->required()
      ->check(CLI::IsMember({"grid", "params", "table3", "convergence", "table4", "all"}));
  sub->add_option("--out", o->out, "Output directory for NAME.md and the SVG pictures")->capture_default_str();
  sub->add_option("--runs", o->runs, "Runs per setting")->check(CLI::Range(1, 100000))->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of the first run")->capture_default_str();
  sub->add_option("--scenarios", o->scenarios, "Directory of the scenario library (default: sim/scenarios)");
  sub->add_option("--jobs", o->jobs, "Runs in parallel (default: one per core)")->check(CLI::Range(1, 256));
  return {sub, [o] { return run_experiment(*o); }};
}

}  // namespace hexnav::cli
