// `hexnav experiment sweeps` (docs/experiments.md "sweeps"): the paper preset swept over phi, psi,
// sigma and the ant count, and 50 x 50 with Table 2's 355 ants, per reading.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "experiments.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/scengen/generator.hpp"
#include "hexnav/viz/chart_svg.hpp"

namespace hexnav::cli::experiments {

// ---- sweeps: phi, psi, sigma, ants; 50 x 50 with Table 2's 355 ants -------------------------

Result<std::string> experiment_sweeps(Context& ctx) {
  const auto& o = ctx.options();
  const int n = std::max(1, o.runs / 3);
  const std::string seeds = std::to_string(n) + " runs per value (seeds " + std::to_string(o.seed) + ".." +
                            std::to_string(o.seed + static_cast<std::uint64_t>(n) - 1) + ")";
  std::string md = "# Sweeps: phi, psi, sigma, ant count; 50 x 50 with 355 ants\n\n";
  md += "One parameter at a time on the literal reading (`paper`) and on the default preset, the others at the "
        "preset's values, 100 iterations; " +
        seeds + ". `hexnav experiment sweeps --runs " + std::to_string(o.runs) + " --seed " + std::to_string(o.seed) +
        "` (a third of --runs per value).\n";
  struct Sweep {
    std::string param;
    std::string meaning;
    std::vector<double> values;
  };
  const std::vector<Sweep> sweeps{
      {"phi", "eq. 9's cost per turn (Table 2: 0.5)", {0, 0.5, 5, 50, 500}},
      {"psi", "eq. 9's cost per radian of turn (Table 2: 0.5)", {0, 0.5, 5, 50, 500}},
      {"sigma", "eq. 10's sigma, x the start-goal distance in cells (0: one cell, the paper's N(0, 1))",
       {0, 0.05, 0.1, 0.25, 0.5, 1}},
      {"ants", "ants per iteration, as a fraction of the free cells (Table 2: one-sixth)", {1.0 / 24, 1.0 / 12, 1.0 / 6, 1.0 / 3}},
  };
  const std::vector<std::string> maps{"terrain-20", "terrain-30"};
  for (const Sweep& sw : sweeps) {
    std::vector<std::vector<std::string>> rows;
    for (const std::string& m : maps) {
      const Result<const RunResult*> solved = ctx.optimum(m);
      if (!solved) return solved.error();
      const double f_opt = (*solved)->metrics.cost.cost;
      const int free_cells = (*ctx.scenario(m))->scenario().map.free_count();  // loaded by optimum()
      for (const bool literal : {true, false}) {
        for (const double v : sw.values) {
          PlannerSpec spec = literal ? reading_spec(Algo::icaco, "paper") : icaco_spec(Preset::defaults);
          std::string shown = viz::format_number(v, 3);
          if (sw.param == "phi") spec.phi = v;
          if (sw.param == "psi") spec.psi = v;
          if (sw.param == "sigma") spec.sigma_per_distance = v;
          if (sw.param == "ants") {
            spec.ants = std::max(1, static_cast<int>(v * free_cells));
            shown = "1/" + viz::format_number(1.0 / v, 0) + " (" + std::to_string(*spec.ants) + ")";
          }
          const auto& runs = ctx.runs_n(m, spec, n, "sweeps: " + m + " " + sw.param + " " + shown);
          const Summary sum = summarize(runs, f_opt);
          rows.push_back({"`" + m + "`", literal ? "paper" : "default", shown, fixed(sum.mean, 2), fixed(sum.variance, 2),
                          std::to_string(sum.optimum_hits) + "/" + std::to_string(sum.runs), fixed(sum.mean_turns, 1),
                          fixed(sum.mean_gap_pct, 2)});
        }
      }
    }
    md += "\n## " + sw.param + ": " + sw.meaning + "\n\n";
    md += markdown_table({"map", "preset", sw.param, "mean", "variance", "hits", "turns", "gap %"}, rows);
  }

  // 50 x 50: Table 2 gives 355 ants; free cells / 6 on random-50 is what the paper preset runs.
  const std::string big = "random-50";
  const Result<const RunResult*> solved = ctx.optimum(big);
  if (!solved) return solved.error();
  const RunResult& big_opt = **solved;
  const double f_opt = big_opt.metrics.cost.cost;
  const int free_cells = (*ctx.scenario(big))->scenario().map.free_count();  // loaded by optimum()
  std::vector<std::pair<std::string, PlannerSpec>> specs;
  PlannerSpec p355 = reading_spec(Algo::icaco, "paper");
  p355.ants = 355;
  specs.emplace_back("ICACO paper, 355 ants (Table 2)", p355);
  specs.emplace_back("ICACO paper, free cells / 6 = " + std::to_string(free_cells / 6) + " ants",
                     reading_spec(Algo::icaco, "paper"));
  PlannerSpec ps = reading_spec(Algo::icaco, "paper-sigma-d1-degrees");
  ps.ants = 355;
  specs.emplace_back("ICACO paper-sigma-d1-degrees, 355 ants", ps);
  specs.emplace_back("ICACO default", icaco_spec(Preset::defaults));
  specs.emplace_back("CACO caco", reading_spec(Algo::caco, "caco"));
  specs.emplace_back("CACO caco-paper", reading_spec(Algo::caco, "caco-paper"));
  specs.emplace_back("CACO caco-paper-die", reading_spec(Algo::caco, "caco-paper-die"));
  std::vector<std::vector<std::string>> rows;
  for (const auto& [label, spec] : specs) {
    const auto& runs = ctx.runs_n(big, spec, n, "sweeps: 50 x 50 " + label);
    const Stats s = stats_of(runs, f_opt);
    rows.push_back({label, fixed(s.sum.mean, 2), fixed(s.sum.variance, 2),
                    std::to_string(s.sum.optimum_hits) + "/" + std::to_string(s.sum.runs), fixed(s.sum.mean_turns, 1),
                    fixed(s.sum.mean_gap_pct, 2), fixed(s.failed_walk_pct, 1),
                    std::to_string(s.sum.with_path) + "/" + std::to_string(s.sum.runs), fixed(s.runtime_ms, 0)});
  }
  rows.push_back({"exact optimum", fixed(f_opt, 2), "0", "-", std::to_string(big_opt.metrics.turns), "0", "-",
                  "1/1", "-"});
  md += "\n## 50 x 50 (`" + big + "`, " + std::to_string(free_cells) + " free cells), Table 2's 355 ants\n\n" + seeds +
        ".\n\n";
  md += markdown_table({"planner", "mean", "variance", "hits", "turns", "gap %", "failed walks %", "paths", "ms/run"}, rows);
  return md;
}

}  // namespace hexnav::cli::experiments
