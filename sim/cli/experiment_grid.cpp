#include <algorithm>
#include <set>

#include "experiments.hpp"
#include "hexnav/viz/chart_svg.hpp"
#include "hexnav/viz/map_svg.hpp"
#include "hexnav/viz/svg.hpp"

namespace hexnav::cli::experiments {

namespace {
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

}  // namespace

// ---- grid: Experiment 1 / Fig. 5 ------------------------------------------------------------

Result<std::string> experiment_grid(Context& ctx) {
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
    const Result<const LoadedScenario*> loaded = ctx.scenario(c.scenario);
    if (!loaded) return loaded.error();
    const LoadedScenario& s = **loaded;
    const auto& runs = ctx.runs(c.scenario, spec, "grid: " + c.scenario + " CACO");
    const Result<const RunResult*> solved = ctx.optimum(c.scenario);
    if (!solved) return solved.error();
    const RunResult& opt = **solved;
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
    if (const Result<void> w = ctx.write(file, viz::render_map_svg(s.scenario(), mo)); !w.ok()) return w.error();
    pictures += "![" + c.grid + "](" + file + ")\n";
  }
  std::string md = "# Experiment 1 (Fig. 5): rectangular vs hexagonal grid, CACO\n\n";
  md += "CACO (`caco`) with the paper's section 6.1 settings (alpha 1, beta 7, rho 0.3, Q 1, 50 ants, 100 "
        "iterations; eta = 1 / distance to the goal, as eq. 7's 1 / d_ij is a constant on a hex grid) on the same "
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

namespace {

constexpr const char* kParamsScenario = "terrain-20";

// One preset's study; `stem` prefixes the pictures ("params-" for the paper preset, as before).
Result<std::string> params_study(Context& ctx, Preset preset, const std::string& stem) {
  const std::string sc = kParamsScenario;
  const Result<const RunResult*> solved = ctx.optimum(sc);
  if (!solved) return solved.error();
  const RunResult& opt = **solved;
  const double optimum = opt.metrics.cost.cost;
  // Table 1: the two parameters not studied stay at alpha 1, beta 7, rho 0.3; Q 1, phi 0.5,
  // psi 0.5, 55 ants, 100 iterations, on the paper preset (no extensions).
  PlannerSpec base = icaco_spec(preset);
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
  const std::string which = preset == Preset::paper ? "paper preset" : "default preset (its extensions on)";
  std::string md = "# Parameter study (Fig. 6, Table 1): ICACO, " + which + ", on `" + sc + "`\n\n";
  md += "ICACO, " + which + ", varying one of alpha, beta, rho with the others at Table 1's values (alpha 1, beta 7, "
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
      const auto& runs = ctx.runs(sc, spec, "params (" + std::string(to_string(preset)) + "): " + p.name + " = " + vs);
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
    co.title = "ICACO (" + std::string(to_string(preset)) + ") on " + sc + ": mean best cost vs iteration, varying " + p.name;
    co.x_label = "iteration";
    co.y_label = "mean best-so-far cost F (km-equivalents)";
    const std::string file = stem + p.name + ".svg";
    if (const Result<void> w = ctx.write(file, viz::render_line_chart_svg(series, co)); !w.ok()) return w.error();
    md += "\n## " + std::string(to_string(preset)) + ": " + p.name + " (Fig. 6" + std::string(p.name == "alpha" ? "a" : p.name == "beta" ? "b" : "c") +
          "; paper: good in " + p.paper_range + ")\n\n";
    md += markdown_table({"value", "final mean cost", "variance", "reaches final at", "hit rate", "mean gap %", "mean turns"},
                         rows);
    md += "\n![" + p.name + "](" + file + ")\n";
  }
  return md;
}

}  // namespace

Result<std::string> experiment_params(Context& ctx) {
  const Result<std::string> paper = params_study(ctx, Preset::paper, "params-");
  if (!paper) return paper;
  const Result<std::string> defaults = params_study(ctx, Preset::defaults, "params-default-");
  if (!defaults) return defaults;
  return *paper + "\n" + *defaults;
}

}  // namespace hexnav::cli::experiments
