#pragma once

#include "hexnav/common/cli11.hpp"

#include <functional>

#include "hexnav/common/result.hpp"

namespace hexnav::cli {

// A subcommand registered on the top-level app, and what to run when it was chosen; run
// returns the process exit status, or the Error of bad input that main prints ("hexnav: ...")
// before exiting 2.
struct Command {
  CLI::App* app = nullptr;
  std::function<Result<int>()> run;
};

Command add_plan_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_experiment_command(CLI::App& app);
Command add_fly_command(CLI::App& app);
Command add_mission_command(CLI::App& app);
Command add_params_command(CLI::App& app);
Command add_command_command(CLI::App& app);
Command add_credentials_command(CLI::App& app);
Command add_import_command(CLI::App& app);
Command add_export_command(CLI::App& app);

}  // namespace hexnav::cli
