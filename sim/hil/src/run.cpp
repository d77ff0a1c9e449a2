#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hexnav/dds/entity.hpp"
#include "hexnav/flight/report.hpp"
#include "hexnav/hil/simulator.hpp"

namespace hexnav::hil {

int run_simulator(const SimOptions& options, const std::atomic<bool>* stop) {
  // Bad input is reported before anything is sent, as `hexnav fly` reports it.
  const Result<Scenario> s = load_scenario(options.scenario);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
    return 2;
  }
  const auto config = executive::ExecutiveConfig::from_overrides(s->uav, s->source);
  if (!config) {
    std::fprintf(stderr, "%s\n", config.error().to_string().c_str());
    return 2;
  }
  if (std::filesystem::exists(options.out) && !std::filesystem::is_directory(options.out)) {
    std::fprintf(stderr, "hexnav-sim: --out %s exists and is not a directory\n", options.out.string().c_str());
    return 2;
  }
  std::ifstream in(options.scenario, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();

  SimOptions o = options;
  if (o.mission_id == 0) o.mission_id = derive_mission_id();
  const Log log = [&](const std::string& line) {
    if (!o.quiet) std::fprintf(stderr, "hexnav-sim: %s\n", line.c_str());
  };
  SimOutcome out;
  try {
    out = run_mission(o, *s, text.str(), *config, log, stop);
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "hexnav-sim: cannot set up DDS on domain %d: %s\n", o.domain, e.what());
    return 1;
  }
  if (!out.result) {
    std::fprintf(stderr, "hexnav-sim: %s\n", out.error.c_str());
    return out.exit_code;
  }
  std::fputs(flight::flight_text(*s, *out.result).c_str(), stdout);
  std::fputs(dds_text(out.dds).c_str(), stdout);
  std::fflush(stdout);
  if (!out.error.empty()) std::fprintf(stderr, "hexnav-sim: the flight ended early: %s\n", out.error.c_str());
  if (auto w = flight::write_flight_outputs(o.out, *s, *out.result, o.seed, dds_json(out.dds)); !w) {
    std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
    return 2;
  }
  std::fputs(flight::outputs_text(o.out).c_str(), stdout);
  return out.exit_code;
}

}  // namespace hexnav::hil
