#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "hexnav/common/result.hpp"

namespace hexnav::cli {

// `hexnav experiment table4`: 0..3 seeded pop-ups on the 20x20 and 30x30 terrain maps, flown
// with ICACO-IDWA (docs/experiments.md#table-4). Writes the Markdown, the pictures and the
// scenario files it flew into out_dir; returns the Markdown, or an Error naming the scenario.
Result<std::string> experiment_table4(const std::filesystem::path& scenario_dir, const std::filesystem::path& out_dir,
                                      std::uint64_t seed, int jobs, const std::function<void(const std::string&)>& progress);

}  // namespace hexnav::cli
