#pragma once

// GCC 12 at -O2 reports a false -Wnull-dereference inside CLI11's own string splitting
// (inlined into our code, so the system-header exemption does not apply).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <functional>

namespace hexnav::cli {

// A subcommand registered on the top-level app, and what to run when it was chosen; run
// returns the process exit status.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_plan_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_experiment_command(CLI::App& app);
Command add_fly_command(CLI::App& app);
Command add_mission_command(CLI::App& app);

}  // namespace hexnav::cli
