#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hexnav/dds/entity.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/flight/fleet.hpp"
#include "hexnav/flight/report.hpp"
#include "hexnav/hil/fleet_mission.hpp"
#include "hexnav/hil/simulator.hpp"
#include "hexnav/log/log.hpp"

namespace hexnav::hil {

namespace {

// A fleet (docs/hil-sim.md#fleets): every vehicle flown, hexnav fly's fleet outputs.
int run_fleet(const SimOptions& o, const Scenario& s, const executive::ExecutiveConfig& config, const Log& progress,
              const std::atomic<bool>* stop) {
  const auto logger = log::logger("hexnav-sim");
  FleetOutcome out;
  try {
    out = run_fleet_mission(o, s, config, progress, stop);
  } catch (const dds::DdsError& e) {
    if (dds::is_security_refusal(e)) {
      logger->error("{}", dds::security_refusal(e));
      return 2;
    }
    logger->error("cannot set up DDS on domain {}: {}", o.domain, e.what());
    return 1;
  }
  if (!out.result) {
    logger->error(out.error);
    return out.exit_code;
  }
  std::fputs(flight::fleet_text(s, *out.result).c_str(), stdout);
  std::fputs(dds_text(out.dds).c_str(), stdout);
  std::fflush(stdout);
  if (!out.error.empty()) logger->warn("the flight ended early: {}", out.error);
  if (auto w = flight::write_fleet_outputs(o.out, s, *out.result, o.seed, dds_json(out.dds)); !w) {
    std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
    return 2;
  }
  std::fputs(("  wrote        " + o.out.string() + "/{summary.json, flight.svg, vehicle-<id>/...}\n").c_str(), stdout);
  return out.exit_code;
}

}  // namespace

int run_simulator(const SimOptions& options, const std::atomic<bool>* stop) {
  // Bad input is reported before anything is sent, as `hexnav fly` reports it.
  if (const Result<void> ok = options.validate(); !ok.ok()) {
    std::fprintf(stderr, "hexnav-sim: %s\n", ok.error().to_string().c_str());
    return 2;
  }
  const Result<Scenario> s = load_scenario(options.scenario);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
    return 2;
  }
  if (s->is_fleet() && options.withhold_from_s) {
    std::fprintf(stderr, "%s:%d: a fleet scenario (vehicles:) is flown with every state: --withhold-state is for one vehicle\n",
                 s->source.c_str(), s->vehicles.front().line);
    return 2;
  }
  const auto config = executive::ExecutiveConfig::from_overrides(s->uav, s->source);
  if (!config) {
    std::fprintf(stderr, "%s\n", config.error().to_string().c_str());
    return 2;
  }
  if (const auto truth = true_vehicle_limits(*s, config->limits); !truth) {
    std::fprintf(stderr, "%s\n", truth.error().to_string().c_str());
    return 2;
  }
  if (std::filesystem::exists(options.out) && !std::filesystem::is_directory(options.out)) {
    std::fprintf(stderr, "hexnav-sim: --out %s exists and is not a directory\n", options.out.string().c_str());
    return 2;
  }

  SimOptions o = options;
  if (o.mission_id == 0) o.mission_id = derive_mission_id();
  // Progress lines and run-time errors through hexnav_log (time stamps, levels, the journal under
  // systemd); what is wrong with the input above stays a plain FILE:LINE line, as hexnav fly's.
  log::Options lo = o.log;
  if (o.quiet) lo.level = std::max(lo.level, spdlog::level::warn);
  log::setup(lo);
  const auto logger = log::logger("hexnav-sim");
  const Log progress = [&](const std::string& line) { logger->info(line); };
  if (s->is_fleet()) return run_fleet(o, *s, *config, progress, stop);
  SimOutcome out;
  try {
    out = run_mission(o, *s, *config, progress, stop);
  } catch (const dds::DdsError& e) {
    if (dds::is_security_refusal(e)) {
      logger->error("{}", dds::security_refusal(e));
      return 2;
    }
    logger->error("cannot set up DDS on domain {}: {}", o.domain, e.what());
    return 1;
  }
  if (!out.result) {
    logger->error(out.error);
    return out.exit_code;
  }
  std::fputs(flight::flight_text(*s, *out.result).c_str(), stdout);
  std::fputs(dds_text(out.dds).c_str(), stdout);
  std::fflush(stdout);
  if (!out.error.empty()) logger->warn("the flight ended early: {}", out.error);
  if (auto w = flight::write_flight_outputs(o.out, *s, *out.result, o.seed, dds_json(out.dds)); !w) {
    std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
    return 2;
  }
  std::fputs(flight::outputs_text(o.out).c_str(), stdout);
  return out.exit_code;
}

}  // namespace hexnav::hil
