#include <cstdio>

#include "commands.hpp"
#include "experiments.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/viz/chart_svg.hpp"
#include "hexnav/viz/map_svg.hpp"
#include "hexnav/viz/svg.hpp"
#include "table4.hpp"

namespace hexnav::cli {

namespace {

using namespace experiments;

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

Result<std::string> experiment_table3(Context& ctx) {
  const auto& o = ctx.options();
  std::vector<std::vector<std::string>> rows;
  std::string pictures;
  for (const MapCase& m : map_cases()) {
    const Result<const RunResult*> solved = ctx.optimum(m.scenario);
    if (!solved) return solved.error();
    const RunResult& opt = **solved;
    const LoadedScenario& s = **ctx.scenario(m.scenario);  // loaded by optimum()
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
    if (const Result<void> w = ctx.write(file, viz::render_map_svg(s.scenario(), mo)); !w.ok()) return w.error();
    pictures += "![" + m.scenario + "](" + file + ")\n";
  }
  std::string md = "# Table 3: stability, CACO vs ICACO\n\n";
  md += "Each algorithm 100 iterations per run; CACO is hexnav's baseline `caco` (Table 1's alpha 1, beta 7, rho "
        "0.3, Q 1; section 6.1's 50 ants; eta = 1 / distance to the goal, stronger than eq. 7's 1 / d_ij, whose "
        "reading `caco-paper` is in the readings study), ICACO with the paper preset (Table 2: alpha 1.5, beta 7, rho 0.3, Q 1, phi 0.5, psi 0.5, "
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

Result<std::string> experiment_convergence(Context& ctx) {
  const auto& o = ctx.options();
  std::vector<std::vector<std::string>> rows;
  std::string pictures;
  for (const MapCase& m : map_cases()) {
    const Result<const RunResult*> solved = ctx.optimum(m.scenario);
    if (!solved) return solved.error();
    const RunResult& opt = **solved;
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
    co.y_label = "best-so-far cost F (km-equivalents)";
    co.width_px = 860;
    co.height_px = 480;
    const std::string file = "convergence-" + m.scenario + ".svg";
    if (const Result<void> w = ctx.write(file, viz::render_line_chart_svg(series, co)); !w.ok()) return w.error();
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

Result<std::string> experiment_table4(Context& ctx) {
  return cli::experiment_table4(ctx.scenario_dir(), ctx.out_dir(), ctx.options().seed, ctx.workers(),
                                [&](const std::string& text) { ctx.progress().update(text); });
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
  const std::vector<std::pair<std::string, Result<std::string> (*)(Context&)>> all{
      {"grid", experiment_grid}, {"params", experiment_params}, {"table3", experiment_table3},
      {"convergence", experiment_convergence}, {"table4", experiment_table4}, {"readings", experiment_readings}, {"paper-terms", experiment_paper_terms}, {"sweeps", experiment_sweeps}};
  // The first experiment that fails stops the command: its Error names the file (and line).
  const auto failed = [&](const Error& e) {
    ctx.progress().clear();
    std::fprintf(stderr, "%s\n", e.to_string().c_str());
    return kExitBadInput;
  };
  for (const auto& [name, fn] : all) {
    if (o.name != "all" && o.name != name) continue;
    const Result<std::string> md = fn(ctx);
    if (!md) return failed(md.error());
    ctx.progress().clear();
    if (const Result<void> w = ctx.write(name + ".md", *md); !w.ok()) return failed(w.error());
    std::fputs(md->c_str(), stdout);
    std::fputs("\n", stdout);
    std::fflush(stdout);
  }
  return kExitOk;
}

}  // namespace

Command add_experiment_command(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* sub = app.add_subcommand("experiment", "Reproduce the paper's experiments (docs/experiments.md)");
  sub->add_option("NAME", o->name, "grid | params | table3 | convergence | table4 | readings | paper-terms | sweeps | all")
      ->required()
      ->check(CLI::IsMember({"grid", "params", "table3", "convergence", "table4", "readings", "paper-terms", "sweeps", "all"}));
  sub->add_option("--out", o->out, "Output directory for NAME.md and the SVG pictures")->capture_default_str();
  sub->add_option("--runs", o->runs, "Runs per setting")->check(CLI::Range(1, 100000))->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of the first run")->capture_default_str();
  sub->add_option("--scenarios", o->scenarios, "Directory of the scenario library (default: sim/scenarios)");
  sub->add_option("--jobs", o->jobs, "Runs in parallel (default: one per core)")->check(CLI::Range(1, 256));
  return {sub, [o] { return run_experiment(*o); }};
}

}  // namespace hexnav::cli
