// Fleets over DDS (docs/hil-sim.md#fleets). Real time (label long: tens of seconds of wall time each).: one planner, one executive per vehicle, one simulator
// flying every vehicle, as separate processes on loopback (every case on its own DDS domain).
#include <catch2/catch.hpp>

#include <signal.h>

#include <algorithm>

#include "fleet_checks.hpp"

using namespace hexnav::test;
using nlohmann::json;

TEST_CASE("a real-time fleet mission over DDS reaches every goal with no separation violation", "[dds][fleet][realtime]") {
  Services s(76);
  const std::string scen = scenario("fleet-corridor-2");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "76", "--realtime",
                                  // 10x: the vehicles meet in the corridor, where a standoff is
                                  // resolved by giving way (docs/executive.md#giving-way)
                                  "--speed", "10", "--keep-logs"},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(fleet_logs(s, s.dir / "mission" / "logs", 2));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("reached") == true);
  CHECK(m.at("separation_violations") == 0);
  CHECK(m.at("violations") == 0);
  CHECK(m.at("min_separation_m").get<double>() >= m.at("separation_m").get<double>());
  for (const auto& v : m.at("vehicles")) CHECK(v.at("reached") == true);
}

TEST_CASE("a vehicle's executive killed mid-flight and restarted: the others keep their separation from it, all arrive",
          "[dds][fleet][restart]") {
  Services s(77);
  const std::string scen = scenario("fleet-corridor-2");
  auto planner = s.planner();
  auto exec1 = s.executive({"--realtime", "--speed", "10", "--vehicle-id", "1"}, "executive-1.log");
  auto exec2 = s.executive({"--realtime", "--speed", "10", "--vehicle-id", "2"}, "executive-2.log");
  // The simulator waits long enough for a new executive (its default gives up after 5 s without a command).
  auto sim = s.sim(scen, {"--realtime", "--speed", "10", "--step-timeout", "120"});

  auto dom = hexnav::dds::open_domain(s.domain);
  hexnav::dds::Participant p(s.domain);
  hexnav::dds::Topic<hexnav_msg_SimClock> ct(p, hexnav::dds::profile::sim_clock());
  // In every partition: a fleet's clocks are each in their vehicle's (dds::fleet_clock_partition).
  hexnav::dds::Reader<hexnav_msg_SimClock> clock(p, ct, hexnav::dds::profile::sim_clock(), "*");
  // Kill vehicle 2's executive well into the flight, some 45 s before the two would meet in the
  // corridor (they pass at about 154 s): vehicle 2 is then in the corridor, vehicle 1 on its way in.
  const bool flying = eventually(
      [&] {
        bool far = false;
        clock.take_each([&](const hexnav_msg_SimClock& c, const dds_sample_info_t& info) {
          if (info.valid_data && c.vehicle_id == 2 && c.tick > 1100) far = true;
        });
        return far;
      },
      120s);
  INFO(fleet_logs(s, s.dir.path(), 2));
  REQUIRE(flying);
  hexnav::dds::Topic<hexnav_msg_VehicleState> stt(p, hexnav::dds::profile::vehicle_state());
  hexnav::dds::Reader<hexnav_msg_VehicleState> states(p, stt, hexnav::dds::profile::vehicle_state());
  REQUIRE(states.wait_for_writers(1, DDS_SECS(10)));
  hexnav_msg_VehicleState last[3]{};
  const auto speed_of_2 = [&] {
    double v = -1.0;
    states.take_each([&](const hexnav_msg_VehicleState& m, const dds_sample_info_t& info) {
      if (!info.valid_data || m.vehicle_id < 1 || m.vehicle_id > 2) return;
      last[m.vehicle_id] = m;
      if (m.vehicle_id == 2) v = m.v_mps;
    });
    return v;
  };
  const auto gap_m = [&] { return std::hypot(last[1].x_m - last[2].x_m, last[1].y_m - last[2].y_m); };
  double v_before = -1.0;
  REQUIRE(eventually([&] { return (v_before = std::max(v_before, speed_of_2())) > 0.0; }, 30s));
  exec2->signal(SIGKILL);
  REQUIRE(exec2->wait_exit(10s).has_value());
  // Vehicle 2's autopilot brakes to its hold (the command-loss fail-safe) while vehicle 1 flies
  // on and keeps its separation from it; then a new executive for vehicle 2 takes the mission and
  // path (durable) and flies it home.
  double v_now = v_before;
  const bool braking = eventually(
      [&] {
        const double v = speed_of_2();
        if (v >= 0.0) v_now = v;
        return v_now < 0.5 * v_before;
      },
      60s);
  INFO("vehicle 2 at " << v_before << " m/s when its executive was killed, " << v_now << " m/s after");
  REQUIRE(braking);
  // Vehicle 1 comes up to the holding vehicle 2 (in the corridor) with no executive for it.
  double closest = gap_m();
  const bool near = eventually(
      [&] {
        speed_of_2();
        closest = std::min(closest, gap_m());
        return closest < 1500.0 || !sim->running();
      },
      120s);
  INFO("vehicle 1 came within " << closest << " m of the holding vehicle 2 (vehicle 2 at " << last[2].v_mps << " m/s)");
  REQUIRE(near);
  REQUIRE(sim->running());
  CHECK(last[2].v_mps < 0.5 * v_before);  // still holding
  auto exec2b = s.executive({"--realtime", "--speed", "10", "--vehicle-id", "2"}, "executive-2-restarted.log");
  const auto st = sim->wait_exit(300s);
  INFO(fleet_logs(s, s.dir.path(), 2));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("reached") == true);
  CHECK(m.at("separation_violations") == 0);
  CHECK(m.at("min_separation_m").get<double>() >= m.at("separation_m").get<double>());
  CHECK(m.at("dds").at("failsafe").at("events").get<int>() >= 1);  // vehicle 2 held while it had no executive
  CHECK(planner->stop() == 0);
  CHECK(exec1->stop() == 0);
  CHECK(exec2b->stop() == 0);
}
