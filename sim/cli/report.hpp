#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "support.hpp"

namespace hexnav::cli {

// Key order as written (the spec's order), not sorted.
using Json = nlohmann::ordered_json;

// [[row, col], ...]
Json cells_json(std::span<const Cell> cells);

// JSON indented like a person would write it: objects and arrays of objects one member per
// line, arrays of numbers (cells, convergence) on one line, so a 100-cell path stays readable.
std::string pretty_json(const Json& j);

// The human summary `hexnav plan` prints: a line per run, the exact optimum, statistics.
std::string plan_summary_text(const LoadedScenario& s, const PlannerSpec& spec,
                              const std::vector<RunResult>& runs, const RunResult& optimum,
                              const Summary& summary);

// The map with the best run's path and, when it differs, the exact optimum dashed.
std::string plan_svg(const LoadedScenario& s, const PlannerSpec& spec, const std::vector<RunResult>& runs,
                     const RunResult& optimum);

// A Markdown table: header row, separator, rows (cells escaped for '|').
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows);

// "ICACO", "CACO", "exact".
std::string algo_title(Algo algo);

}  // namespace hexnav::cli
