// The lockstep contract end to end, in one process: the test plays the simulator (vehicle
// model, pop-ups with hexnav fly's appearance rule and guard) and the mission planner
// (flight::replan_around with seed + k) over DDS, the service flies; the trajectory must be
// hexnav fly's, bit for bit (docs/dds.md#lockstep).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/common/threat_field.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/flight/flight.hpp"
#include "peer.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::test;

namespace {

std::filesystem::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? std::filesystem::path(s) : std::filesystem::path(HEXNAV_SOURCE_DIR_DEFAULT);
}

struct Recorded {
  double t_s;
  VehicleState state;
  hexnav_msg_ExecMode mode;
};

// external: fly against a hexnav-executive already running on domain_id (CYCLONEDDS_URI's
// config) instead of an in-process service.
void fly_over_dds(const std::string& name, dds_domainid_t domain_id, bool external = false) {
  const std::filesystem::path file = source_dir() / "sim" / "scenarios" / (name + ".yaml");
  std::ifstream in(file);
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  const Result<Scenario> loaded = parse_scenario(text.str(), file.string());
  REQUIRE(loaded.ok());
  const Scenario& sc = *loaded;
  const Map& map = sc.map;
  const Grid& grid = map.grid();
  const CostModel model = sc.cost_model();
  const std::uint64_t seed = 1;

  flight::FlightOptions opts;
  opts.exec = ExecutiveConfig::from_overrides(sc.uav, sc.source).value();
  opts.seed = seed;
  const flight::Planner planner = flight::icaco_planner();
  const Result<flight::FlightResult> ref = flight::fly(sc, opts, planner);
  REQUIRE(ref.ok());

  std::optional<dds::Domain> domain;
  std::optional<ExecutiveService> service;
  // A running executive ignores a mission id it has seen: a new one per run.
  const std::uint64_t mission = external ? static_cast<std::uint64_t>(std::time(nullptr)) : 1;
  if (!external) {
    domain.emplace(domain_id, dds::loopback_config_xml());
    service.emplace(test_options(domain_id));
    service->start();
  }
  Peer peer(domain_id);
  peer.wait_for_executive();

  // Ground station and planner: the mission, then its initial plan.
  peer.send_mission(mission, sc, seed);  // the scenario's fields, as the ground station sends them
  const flight::Plan plan = planner(map, model, sc.start, sc.goal, seed);
  REQUIRE_FALSE(plan.cells.empty());
  const std::vector<Vec2> nodes = path_points(grid, key_nodes(grid, plan.cells));
  peer.send_path(mission, 1, nodes);
  REQUIRE(peer.wait_status([&](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == mission && s.plan_id == 1; }));

  // The simulator: exactly hexnav fly's loop, with the executive over DDS.
  const ExecutiveConfig& ec = opts.exec;
  const double dt = ec.idwa.control_period_s;
  const PathMetrics metrics = path_metrics(map, model, plan.cells);
  const double max_time = 4.0 * metrics.cost.length_km * 1000.0 / ec.limits.v_max_mps + (ec.max_replans + 1) * ec.block_timeout_s + 120.0;
  ThreatField truth(map, std::max<int>(1, static_cast<int>(sc.popups.size())));
  VehicleState init;
  init.position_m = grid.center(sc.start);
  if (nodes.size() > 1) {
    const Vec2 d = nodes[1] - nodes[0];
    init.heading_rad = std::atan2(d.y, d.x);
  }
  VehicleModel vehicle(ec.limits, init);
  std::vector<bool> appeared(sc.popups.size(), false);
  std::vector<Recorded> rec;
  std::uint32_t answered = 0;
  std::vector<double> step_us;  // VelocityCommand.cycle_us: the tick until its command was written
  const auto steps = static_cast<long>(std::ceil(max_time / dt));
  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const VehicleState now = vehicle.state();
    for (std::size_t i = 0; i < sc.popups.size(); ++i) {
      const Popup& p = sc.popups[i];
      if (appeared[i] || t + 1e-9 < p.appear_s) continue;
      if (opts.popup_guard_m > 0 && distance(now.position_m, p.center_m) < p.radius_m + opts.popup_guard_m) continue;
      appeared[i] = true;
      truth.set_popup(static_cast<int>(i), p.center_m, p.radius_m);
      peer.send_threat(static_cast<std::int32_t>(i), p.center_m, p.radius_m);
    }
    const auto seq = static_cast<std::uint64_t>(k + 1);
    peer.send_state(seq, k * kPeriodNs, now);
    peer.send_clock(static_cast<std::uint64_t>(k), mission, seq);
    const auto cmd = peer.wait_command(static_cast<std::uint64_t>(k));
    REQUIRE(cmd);
    REQUIRE(cmd->state_seq == seq);
    step_us.push_back(cmd->cycle_us);
    if (cmd->replan_request_id > answered) {
      // The planner's answer, before the next tick (planning costs no simulated time).
      const auto req = peer.wait_replan(cmd->replan_request_id);
      REQUIRE(req);
      std::vector<KnownPopup> avoid;
      for (const hexnav_msg_Disk& d : peer.last_avoid()) avoid.push_back({d.threat_id, {d.center_m.x_m, d.center_m.y_m}, d.radius_m});
      const flight::ReplanAnswer a = flight::replan_around(map, model, {req->from_m.x_m, req->from_m.y_m}, sc.goal, avoid, req->inflation_m,
                                                           planner, seed + req->request_id);
      if (a.plan.cells.empty()) {
        peer.send_path(mission, 1 + req->request_id, std::span<const Vec2>{}, hexnav_msg_PLAN_NO_PATH, a.plan.message.c_str());
      } else {
        peer.send_path(mission, 1 + req->request_id, hexnav::planner::replan_points(grid, a));
      }
      answered = req->request_id;
    }
    if (cmd->mode == hexnav_msg_MODE_ARRIVED || cmd->mode == hexnav_msg_MODE_ABORTED) break;
    vehicle.step({cmd->v_mps, cmd->omega_radps}, dt);
    rec.push_back({t + dt, vehicle.state(), cmd->mode});
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (service) {
    service->stop();
    service->join();
  }

  INFO(name << ": hexnav fly ended '" << ref->end_reason << "' after " << ref->samples.size() - 1 << " periods, DDS after " << rec.size());
  REQUIRE(ref->samples.size() == rec.size() + 1);
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const flight::Sample& r = ref->samples[i + 1];
    INFO("period " << i << " t " << r.t_s);
    REQUIRE(rec[i].t_s == r.t_s);
    REQUIRE(rec[i].state.position_m.x == r.state.position_m.x);  // bit for bit
    REQUIRE(rec[i].state.position_m.y == r.state.position_m.y);
    REQUIRE(rec[i].state.heading_rad == r.state.heading_rad);
    REQUIRE(rec[i].state.v_mps == r.state.v_mps);
    REQUIRE(rec[i].state.omega_radps == r.state.omega_radps);
    REQUIRE(rec[i].mode == adapter::to_msg(r.mode));
  }
  CHECK(answered == static_cast<std::uint32_t>(ref->replans));
  const flight::CycleStats until_command = flight::cycle_stats(step_us, dt);
  if (external) {
    WARN(name << " against the running executive: " << rec.size() << " ticks in " << wall_s << " s wall; until the command: p50 "
              << until_command.p50_us << " p99 " << until_command.p99_us << " (its --stats-json has the tick work)");
    return;
  }
  const adapter::RunStats st = service->run_stats();
  CHECK(st.counters.sync_timeouts == 0);
  CHECK(st.counters.rejected_states + st.counters.rejected_paths + st.counters.rejected_threats == 0);
  WARN(name << " over DDS lockstep: " << rec.size() << " ticks in " << wall_s << " s wall, " << ref->replans << " replans, end '"
            << ref->end_reason << "'; tick work us p50 " << st.work_p50_us << " p99 " << st.work_p99_us << " max "
            << st.work_max_us << " mean " << st.work_mean_us << "; until the command: p50 " << until_command.p50_us << " p99 "
            << until_command.p99_us << " (hexnav fly step: p50 " << ref->cycle.p50_us << " p99 "
            << ref->cycle.p99_us << ")");
}

}  // namespace

TEST_CASE("a lockstep mission over DDS flies hexnav fly's trajectory bit for bit: terrain-20-popups (a replan)",
          "[executive][dds][lockstep][fly]") {
  fly_over_dds("terrain-20-popups", 30);
}

TEST_CASE("a lockstep mission over DDS flies hexnav fly's trajectory bit for bit: terrain-30-popups",
          "[executive][dds][lockstep][fly]") {
  fly_over_dds("terrain-30-popups", 31);
}

// Drives a separately started `hexnav-executive --lockstep --domain N` (set HEXNAV_EXECUTIVE_DOMAIN=N):
// the service as its own process, for timing (hidden: run it by its tag).
TEST_CASE("terrain-30-popups against a running hexnav-executive (HEXNAV_EXECUTIVE_DOMAIN)", "[.][external]") {
  const char* d = std::getenv("HEXNAV_EXECUTIVE_DOMAIN");
  if (d == nullptr) {
    WARN("HEXNAV_EXECUTIVE_DOMAIN is not set: nothing to drive");
    return;
  }
  fly_over_dds("terrain-30-popups", static_cast<dds_domainid_t>(std::atoi(d)), true);
}
