// hexnav-sim: the hardware-in-the-loop simulator of the DDS flight system (docs/hil-sim.md).
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "hexnav/dds/security.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/hil/simulator.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const hexnav::hil::ParsedArgs parsed = hexnav::hil::parse_args(args);
  std::fputs(parsed.out.c_str(), stdout);
  std::fputs(parsed.err.c_str(), stderr);
  if (!parsed.options) return parsed.exit_code;
  // Told to be secure and unable to: refuse to start, naming the file and the fault (status 2).
  const hexnav::Result<std::string> banner = hexnav::dds::setup_security(parsed.options->security, parsed.options->plain, {"sim-*"});
  if (!banner) {
    std::fprintf(stderr, "hexnav-sim: %s\n", banner.error().to_string().c_str());
    return 2;
  }
  // Plain (asked for) says nothing (the first line on stderr stays the mission's own).
  if (!parsed.options->quiet && hexnav::dds::credentials_in_use()) std::fprintf(stderr, "hexnav-sim: %s\n", banner->c_str());

  // SIGINT/SIGTERM end the mission early: the record so far is still written (exit 1).
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    return hexnav::hil::run_simulator(*parsed.options, &g_stop);
  } catch (const std::exception& e) {
    if (hexnav::dds::is_security_refusal(e)) {
      std::fprintf(stderr, "hexnav-sim: %s\n", hexnav::dds::security_refusal(e).c_str());
      return 2;
    }
    std::fprintf(stderr, "hexnav-sim: internal error: %s\n", e.what());
    return 3;
  }
}
