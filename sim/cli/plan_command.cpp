#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "hexnav/common/param_cli.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/replan.hpp"
#include "hexnav/viz/map_svg.hpp"
#include "report.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

struct PlanOptions {
  std::string scenario;
  std::string algo = "icaco";
  int runs = 1;
  std::uint64_t seed = 1;
  std::string json;
  std::string svg;
  std::string preset = "default";
  std::string reading;
  std::string world = "hexnav";
  int threads = 0;
  int iterations = 0;
  double deadline_ms = 0.0;
};

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json run_json(const RunResult& r, const planner::Plan& optimum) {
  Json j;
  j["seed"] = r.seed;
  j["status"] = std::string(planner::to_string(r.plan.status));
  if (r.has_path) {
    j["cost"] = r.metrics.cost.cost;
    j["length_km"] = r.metrics.cost.length_km;
    j["threat_cost"] = r.metrics.cost.threat;
    j["turns"] = r.metrics.turns;
    // The fewest turns of any optimal path (the exact planner's certificate), beside the run's.
    j["fewest_turns_at_optimum"] = optimum.optimum_turns ? Json(*optimum.optimum_turns) : Json(nullptr);
    j["gap_to_optimum_pct"] = finite_or_null(gap_pct(r.metrics.cost.cost, optimum.cost));
  } else {
    j["cost"] = nullptr;
    j["length_km"] = nullptr;
    j["threat_cost"] = nullptr;
    j["turns"] = nullptr;
    j["gap_to_optimum_pct"] = nullptr;
  }
  j["cells"] = cells_json(r.plan.cells);
  j["key_nodes"] = cells_json(r.key_nodes);
  j["best_iteration"] = r.plan.best_iteration;
  j["iterations"] = r.plan.iterations;
  // +inf (no ant has arrived yet) has no JSON spelling: null.
  Json conv = Json::array();
  for (double c : r.plan.convergence) conv.push_back(finite_or_null(c));
  j["convergence"] = std::move(conv);
  j["runtime_ms"] = r.plan.runtime_ms;
  // The planner's own certificate (ICACO, exact): its gap to the optimum it computed.
  const auto certified = r.plan.gap_pct();
  j["certified_gap_pct"] = certified ? finite_or_null(*certified) : Json(nullptr);
  return j;
}

Result<void> check_output_dir(const std::string& file, const char* flag) {
  if (file.empty()) return {};
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    return Error{std::string(flag) + " " + file, "directory " + parent.string() + " does not exist", ErrorKind::not_found};
  }
  if (std::filesystem::is_directory(file, ec)) return Error{"", std::string(flag) + " " + file + " is a directory"};
  return {};
}

Result<int> run_plan(const PlanOptions& o) {
  PlannerSpec spec;
  spec.algo = *algo_from_string(o.algo);  // CLI11 checked the names
  spec.preset = *preset_from_string(o.preset);
  spec.reading = o.reading;
  spec.iterations = o.iterations;
  spec.threads = o.threads;
  spec.deadline_ms = o.deadline_ms;
  if (Result<void> ok = check_spec(spec); !ok.ok()) return ok.error();
  if (Result<void> ok = check_output_dir(o.json, "--json"); !ok.ok()) return ok.error();
  if (Result<void> ok = check_output_dir(o.svg, "--svg"); !ok.ok()) return ok.error();

  auto loaded = load(o.scenario);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().to_string().c_str());
    return kExitBadInput;
  }
  if (o.world == "paper") {
    auto w = paper_world((*loaded)->scenario());
    if (!w) {
      std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
      return kExitBadInput;
    }
    loaded = std::make_unique<LoadedScenario>(std::move(w).value());
  }
  const LoadedScenario& ls = **loaded;
  const Scenario& sc = ls.scenario();
  const planner::Problem problem = ls.problem();

  const planner::Plan optimum = planner::plan_exact(problem, {});
  if (optimum.cells.empty()) {
    std::fprintf(stderr, "%s: the exact planner found no path: %s\n", o.scenario.c_str(), optimum.message.c_str());
    return kExitNoPath;
  }
  const RunResult opt = evaluate(ls, 0, optimum);

  ProgressLine progress;
  std::vector<RunResult> runs;
  runs.reserve(static_cast<std::size_t>(o.runs));
  for (int k = 1; k <= o.runs; ++k) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k - 1);
    planner::ProgressFn fn;
    if (progress.enabled()) {
      fn = [&, k](const planner::Progress& p) {
        progress.update("plan " + std::string(to_string(spec.algo)) + ": run " + std::to_string(k) + "/" +
                        std::to_string(o.runs) + "  iteration " + std::to_string(p.iteration) + "/" +
                        std::to_string(p.max_iterations) + "  best " + fixed(p.best_cost));
      };
    }
    runs.push_back(evaluate(ls, seed, run_planner(spec, problem, seed, fn)));
  }
  progress.clear();

  const Summary sum = summarize(runs, opt.metrics.cost.cost);
  std::fputs(plan_summary_text(ls, spec, runs, opt, sum).c_str(), stdout);
  if (spec.deadline_ms > 0.0) {
    int at_deadline = 0;
    int exact = 0;
    int empty = 0;
    for (const RunResult& r : runs) {
      const bool cut = r.plan.status == planner::Status::deadline_exceeded;
      at_deadline += cut ? 1 : 0;
      exact += cut && r.plan.message == planner::kExactFallbackMessage ? 1 : 0;
      empty += cut && !r.has_path ? 1 : 0;
    }
    std::printf("deadline %s ms per run: %d of %zu runs stopped by it (%d with their best path so far, %d before any "
                "ant reached the goal: the exact path, as a replan answers%s); the others finished or reached the "
                "certified optimum\n",
                fixed(spec.deadline_ms).c_str(), at_deadline, runs.size(), at_deadline - exact - empty, exact,
                empty > 0 ? (", " + std::to_string(empty) + " without any path").c_str() : "");
  }

  if (!o.json.empty()) {
    Json j;
    j["scenario"] = sc.name;
    j["algorithm"] = std::string(to_string(spec.algo));
    if (spec.algo != Algo::exact) {
      // CACO has one preset, hexnav's own baseline ("caco": Table 1's parameters, eta 1/d_jE),
      // whatever --preset says; its readings are named by "reading".
      j["preset"] = spec.algo == Algo::caco ? std::string("caco") : std::string(to_string(spec.preset));
      if (!spec.reading.empty()) j["reading"] = spec.reading;
      j["max_iterations"] = effective_iterations(spec);
    }
    j["weights"] = {{"k1", sc.weights.k1}, {"k2", sc.weights.k2}};
    Json rj = Json::array();
    for (const RunResult& r : runs) rj.push_back(run_json(r, optimum));
    j["runs"] = std::move(rj);
    j["optimum"] = {{"cost", opt.metrics.cost.cost},
                    {"length_km", opt.metrics.cost.length_km},
                    {"threat_cost", opt.metrics.cost.threat},
                    {"turns", opt.metrics.turns},
                    {"fewest_turns", opt.plan.optimum_turns ? Json(*opt.plan.optimum_turns) : Json(nullptr)},
                    {"cells", cells_json(opt.plan.cells)},
                    {"key_nodes", cells_json(opt.key_nodes)}};
    Json s;
    s["mean"] = sum.mean ? Json(*sum.mean) : Json(nullptr);
    s["variance"] = sum.variance ? Json(*sum.variance) : Json(nullptr);
    s["optimum_hits"] = sum.optimum_hits;
    s["mean_turns"] = sum.mean_turns ? Json(*sum.mean_turns) : Json(nullptr);
    s["variance_kind"] = "sample";
    s["runs_with_path"] = sum.with_path;
    s["mean_gap_to_optimum_pct"] = sum.mean_gap_pct ? finite_or_null(*sum.mean_gap_pct) : Json(nullptr);
    j["summary"] = std::move(s);
    const auto w = write_file_atomic(o.json, pretty_json(j));
    if (!w) {
      std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
      return kExitBadInput;
    }
  }
  if (!o.svg.empty()) {
    const auto w = write_file_atomic(o.svg, plan_svg(ls, spec, runs, opt));
    if (!w) {
      std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
      return kExitBadInput;
    }
  }
  return sum.with_path == sum.runs ? kExitOk : kExitNoPath;
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a global path for a scenario and compare it with the exact optimum");
  sub->add_option("SCENARIO", o->scenario, "Scenario YAML file (docs/scenarios.md)")->required();
  sub->add_option("--algo", o->algo, "Planner: icaco | caco | exact")
      ->check(CLI::IsMember({"icaco", "caco", "exact"}))
      ->capture_default_str();
  sub->add_option("--runs", o->runs, "Independent runs; run k uses seed S+k-1")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed S of the first run")->capture_default_str();
  sub->add_option("--json", o->json, "Write the results as JSON (docs/cli.md)");
  sub->add_option("--svg", o->svg, "Write a picture of the map and the best path");
  sub->add_option("--preset", o->preset, "Ant colony parameters: default | paper (Table 1/2)")
      ->check(CLI::IsMember({"default", "paper"}))
      ->capture_default_str();
  sub->add_option("--reading", o->reading,
                  "A named reading of the paper (docs/model.md#readings): icaco paper | paper-sigma | paper-degrees | "
                  "paper-d1 | ... ; caco caco | caco-die | caco-paper | caco-paper-die. Replaces --preset");
  sub->add_option("--world", o->world,
                  "hexnav: threats are passable disks with a cost; paper: their cores (half the radius) are blocked "
                  "cells, as the paper's rule C_R reads")
      ->check(CLI::IsMember({"hexnav", "paper"}))
      ->capture_default_str();
  // Ranges from the planners' tables (ICACO's and CACO's agree on these two).
  sub->add_option("--threads", o->threads, "Planner threads (default: the planner's own choice)")
      ->check(params::cli_check(planner::icaco_params(), "threads"));
  sub->add_option("--iterations", o->iterations, "Iterations per run (default: the preset's, 100)")
      ->check(params::cli_check(planner::icaco_params(), "iterations"));
  sub->add_option("--deadline-ms", o->deadline_ms,
                  "Anytime: stop each run this many ms after it starts (and at the certified optimum); the best path "
                  "so far and its gap to the optimum; ICACO answers the exact path when no ant reached the goal in time, as a "
                  "replan does (docs/mission-planner.md#anytime-replans)")
      ->check(params::cli_check(params::Range::closed(0.0, 3.6e6), "ms"));
  return {sub, [o] { return run_plan(*o); }};
}

}  // namespace hexnav::cli
