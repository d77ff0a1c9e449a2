#include <cstdio>
#include <exception>
#include <vector>

#include "commands.hpp"
#include "hexnav/common/heap.hpp"
#include "support.hpp"

int main(int argc, char** argv) {
  // Plans reuse the pages of the plans before them (docs/mission-planner.md#icaco-at-scale).
  hexnav::retain_freed_memory();
  CLI::App app{"hexnav: UAV path planning on hexagonal grids (ICACO-IDWA). See docs/cli.md."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hexnav 0.1.0");
  const std::vector<hexnav::cli::Command> commands{hexnav::cli::add_plan_command(app),
                                                    hexnav::cli::add_experiment_command(app),
                                                    hexnav::cli::add_generate_command(app),
                                                    hexnav::cli::add_fly_command(app),
                                                    hexnav::cli::add_mission_command(app),
                                                    hexnav::cli::add_params_command(app),
                                                    hexnav::cli::add_command_command(app),
                                                    hexnav::cli::add_credentials_command(app),
                                                    hexnav::cli::add_import_command(app),
                                                    hexnav::cli::add_export_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (and usage); its own codes (105, 106, ...) become the
    // documented "bad input" status, help and --version stay 0.
    const int code = app.exit(e);
    return code == 0 ? hexnav::cli::kExitOk : hexnav::cli::kExitBadInput;
  }
  // The process edge: bad input comes back as an Error; an exception here is a bug or a library
  // failing (std::bad_alloc, a DDS entity that cannot be created), reported once.
  try {
    for (const auto& c : commands) {
      if (!c.app->parsed()) continue;
      const hexnav::Result<int> status = c.run();
      if (status) return *status;
      std::fprintf(stderr, "hexnav: %s\n", status.error().to_string().c_str());
      return hexnav::cli::kExitBadInput;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexnav: internal error: %s\n", e.what());
    return 3;
  }
  return hexnav::cli::kExitBadInput;
}
