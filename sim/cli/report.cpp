#include "report.hpp"

#include <cstdio>

#include "hexnav/viz/map_svg.hpp"
#include "hexnav/viz/svg.hpp"

namespace hexnav::cli {

Json cells_json(std::span<const Cell> cells) {
  Json a = Json::array();
  for (Cell c : cells) a.push_back({c.row, c.col});
  return a;
}

namespace {

bool is_flat(const Json& j) {
  if (!j.is_array()) return !j.is_object();
  for (const auto& e : j) {
    if (e.is_object()) return false;
    if (e.is_array()) {
      for (const auto& x : e) {
        if (x.is_structured()) return false;
      }
    }
  }
  return true;
}

void pretty(const Json& j, int indent, std::string& out) {
  if (is_flat(j) || j.empty()) {
    out += j.dump();
    return;
  }
  const std::string in(static_cast<std::size_t>(indent + 2), ' ');
  const bool obj = j.is_object();
  out += obj ? "{\n" : "[\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += in;
    if (obj) out += Json(it.key()).dump() + ": ";
    pretty(*it, indent + 2, out);
  }
  out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + (obj ? "}" : "]");
}

}  // namespace

std::string pretty_json(const Json& j) {
  std::string out;
  pretty(j, 0, out);
  out += "\n";
  return out;
}

std::string algo_title(Algo algo) {
  switch (algo) {
    case Algo::icaco: return "ICACO";
    case Algo::caco: return "CACO";
    case Algo::exact: return "exact";
  }
  return "?";
}

namespace {

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

std::string grid_text(const Scenario& sc) {
  const Grid& g = sc.map.grid();
  return std::string(to_string(g.layout())) + " " + std::to_string(g.rows()) + " x " +
         std::to_string(g.cols()) + ", spacing " + viz::format_number(g.spacing_m(), 1) + " m, " +
         std::to_string(sc.map.free_count()) + " free cells, F = " + viz::format_number(sc.weights.k1, 3) +
         " f + " + viz::format_number(sc.weights.k2, 3) + " C";
}

}  // namespace

std::string plan_summary_text(const LoadedScenario& s, const PlannerSpec& spec,
                              const std::vector<RunResult>& runs, const RunResult& optimum,
                              const Summary& summary) {
  const Scenario& sc = s.scenario();
  std::string out;
  out += "scenario " + sc.name + ": " + grid_text(sc) + "\n";
  out += "algorithm " + std::string(to_string(spec.algo));
  if (spec.algo != Algo::exact) {
    // A reading replaces the preset (docs/model.md "Readings"); CACO without one is hexnav's
    // baseline `caco`, not the paper's Table 1 CACO (`caco-paper`).
    out += !spec.reading.empty()    ? " (reading " + spec.reading + ", "
           : spec.algo == Algo::caco ? std::string(" (caco baseline, ")
                                     : " (preset " + std::string(to_string(spec.preset)) + ", ";
    out += std::to_string(effective_iterations(spec)) + " iterations; " + describe_config(spec, s.problem()) + ")";
  }
  out += ", " + std::to_string(runs.size()) + (runs.size() == 1 ? " run" : " runs");
  if (!runs.empty()) {
    out += ", seed" + std::string(runs.size() > 1 ? "s " : " ") + std::to_string(runs.front().seed);
    if (runs.size() > 1) out += ".." + std::to_string(runs.back().seed);
  }
  out += "\n\n";
  const std::vector<std::pair<const char*, std::size_t>> cols{
      {"run", 4}, {"seed", 6}, {"cost", 10}, {"length_km", 11}, {"threat", 9}, {"turns", 7},
      {"key_nodes", 11}, {"best_iter", 11}, {"runtime_ms", 12}, {"gap_%", 8}};
  for (const auto& [name, w] : cols) out += pad(name, w);
  out += "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult& r = runs[i];
    out += pad(std::to_string(i + 1), 4) + pad(std::to_string(r.seed), 6);
    if (r.has_path) {
      out += pad(fixed(r.metrics.cost.cost, 3), 10) + pad(fixed(r.metrics.cost.length_km, 3), 11) +
             pad(fixed(r.metrics.cost.threat, 3), 9) + pad(std::to_string(r.metrics.turns), 7) +
             pad(std::to_string(r.key_nodes.size()), 11);
    } else {
      out += pad("no path", 10) + pad("-", 11) + pad("-", 9) + pad("-", 7) + pad("-", 11);
    }
    out += pad(std::to_string(r.plan.best_iteration), 11) + pad(fixed(r.plan.runtime_ms, 1), 12);
    out += pad(r.has_path ? fixed(gap_pct(r.metrics.cost.cost, optimum.metrics.cost.cost), 2) : "-", 8);
    if (r.plan.status != planner::Status::ok) out += "  (" + std::string(planner::to_string(r.plan.status)) + ")";
    out += "\n";
  }
  out += "\nexact optimum: cost " + fixed(optimum.metrics.cost.cost, 3) + ", length " +
         fixed(optimum.metrics.cost.length_km, 3) + " km, threat " + fixed(optimum.metrics.cost.threat, 3) +
         ", " + std::to_string(optimum.metrics.turns) + " turns (the fewest of any optimal path), " +
         std::to_string(optimum.key_nodes.size()) + " key nodes\n";
  if (runs.size() == 1 && runs.front().has_path) {
    out += "gap to optimum: " + fixed(*summary.mean_gap_pct, 2) + " %" +
           (summary.optimum_hits == 1 ? " (optimum found)" : "") + "\n";
  } else if (runs.size() > 1) {
    out += "summary: " + std::to_string(summary.with_path) + "/" + std::to_string(summary.runs) +
           " runs found a path; mean " + fixed(summary.mean, 3) + ", variance " + fixed(summary.variance, 3) +
           " (sample, n-1), optimum hits " + std::to_string(summary.optimum_hits) + "/" +
           std::to_string(summary.runs) + ", mean turns " + fixed(summary.mean_turns, 2) + " (fewest at the optimum " +
           std::to_string(optimum.metrics.turns) + "), mean gap " +
           fixed(summary.mean_gap_pct, 2) + " %\n";
  }
  return out;
}

std::string plan_svg(const LoadedScenario& s, const PlannerSpec& spec, const std::vector<RunResult>& runs,
                     const RunResult& optimum) {
  const Scenario& sc = s.scenario();
  viz::MapSvgOptions o;
  const RunResult* best = nullptr;
  std::size_t best_k = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].has_path && (best == nullptr || runs[k].metrics.cost.cost < best->metrics.cost.cost)) {
      best = &runs[k];
      best_k = k + 1;
    }
  }
  o.title = sc.name + ": " + algo_title(spec.algo) + " path";
  if (best != nullptr) {
    std::string label = algo_title(spec.algo);
    if (runs.size() > 1) label += " best of " + std::to_string(runs.size()) + " (run " + std::to_string(best_k) + ")";
    if (spec.algo != Algo::exact) label += ", seed " + std::to_string(best->seed);
    label += ": F = " + fixed(best->metrics.cost.cost, 2) + ", " + std::to_string(best->metrics.turns) + " turns";
    o.paths.push_back({best->plan.cells, label, "#D55E00", false, true, 3.0});
  }
  if (best == nullptr || best->plan.cells != optimum.plan.cells) {
    o.paths.push_back({optimum.plan.cells,
                       "exact optimum: F = " + fixed(optimum.metrics.cost.cost, 2) + ", " +
                           std::to_string(optimum.metrics.turns) + " turns",
                       "#0072B2", true, best == nullptr, 2.0});
  }
  return viz::render_map_svg(sc, o);
}

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  const auto cell = [](const std::string& v) {
    std::string out;
    for (char ch : v) {
      if (ch == '|') out += "\\|";
      else if (ch == '\n') out += ' ';
      else out += ch;
    }
    return out;
  };
  std::string t = "|";
  for (const auto& h : header) t += " " + cell(h) + " |";
  t += "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) t += i == 0 ? " --- |" : " ---: |";
  t += "\n";
  for (const auto& row : rows) {
    t += "|";
    for (const auto& v : row) t += " " + cell(v) + " |";
    t += "\n";
  }
  return t;
}

}  // namespace hexnav::cli
