#pragma once

// hexnav-bridge's options (docs/bridge.md#options): the numbers in one parameter table
// (common/param_table.hpp), bridge_params(), which gives the command line's flags, their ranges
// and help, validate() and the docs table, so none of them can disagree.

#include <cstddef>
#include <cstdint>
#include <string>

#include "hexnav/bridge/bridge_service.hpp"
#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_table.hpp"
#include "hexnav/common/result.hpp"

namespace hexnav::bridge {

// The network side (server/server.hpp): where it listens and how much it queues per client.
struct ServerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8765;
  std::size_t queue_frames = 1024;  // per client
};

// Everything hexnav-bridge is told: the DDS side's options, the server's and the process's own.
struct ProgramOptions {
  BridgeOptions bridge;
  ServerOptions server;
  double status_period_s = 10.0;  // between status log lines; 0: none
  double exit_after_s = 0.0;      // wall seconds until it exits 0; 0: until SIGINT or SIGTERM
  std::string security;           // the observer role's credentials directory ("" $HEXNAV_SECURITY_DIR)
  bool plain = false;             // without DDS Security, asked for explicitly

  // Ok when usable, else an Error at the bad field and why (bridge_params()).
  Result<void> validate() const;
};

// The table: validate(), hexnav-bridge's numeric flags, the docs/bridge.md#options table.
const params::Table<ProgramOptions>& bridge_params();

// hexnav-bridge's options on `app` (numbers from the table, the rest by hand), setting `o`,
// which must outlive parsing. main() and the tests parse the same command line.
void add_cli_options(CLI::App& app, ProgramOptions& o);

}  // namespace hexnav::bridge
