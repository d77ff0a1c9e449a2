// Fleets over DDS (docs/hil-sim.md#fleets). Lockstep: hexnav fly's fleet, byte for byte.: one planner, one executive per vehicle, one simulator
// flying every vehicle, as separate processes on loopback (every case on its own DDS domain).
#include <catch2/catch.hpp>

#include <algorithm>

#include "fleet_checks.hpp"
#include "hexnav/dds/endpoint.hpp"

using namespace hexnav::test;
using nlohmann::json;


TEST_CASE("a lockstep fleet over DDS (one executive per vehicle) flies hexnav fly's fleet byte for byte", "[dds][fleet]") {
  Services s(75);
  const std::string scen = scenario("fleet-corridor-2");
  Process mission(bin("hexnav"),
                  {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", std::to_string(s.domain), "--keep-logs"},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(fleet_logs(s, s.dir / "mission" / "logs", 2));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("reached") == true);
  CHECK(m.at("separation_violations") == 0);
  CHECK(fs::exists(s.dir / "mission" / "logs" / "executive-1.log"));
  CHECK(fs::exists(s.dir / "mission" / "logs" / "executive-2.log"));
  CHECK(m.at("dds").at("step_timeouts") == 0);
  check_same_fleet(s.dir / "mission", fly_fleet(s, scen));
  CHECK(fs::exists(s.dir / "mission" / "flight.svg"));
}


TEST_CASE("a lockstep four-vehicle crossing over DDS flies hexnav fly's fleet byte for byte", "[dds][fleet][plain]") {
  Services s(test_domain(78, 215));
  const std::string scen = scenario("fleet-cross-4");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", std::to_string(s.domain)},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(fleet_logs(s, s.dir / "mission" / "logs", 4));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  CHECK_FALSE(fs::exists(s.dir / "mission" / "logs"));  // a clean run keeps no logs
  check_same_fleet(s.dir / "mission", fly_fleet(s, scen));
}

TEST_CASE("an interrupted lockstep fleet mission reports the simulated time its vehicles flew", "[dds][fleet][interrupt]") {
  Services s(79);
  const std::string scen = scenario("fleet-cross-4");
  // The clocks, read here: the interrupt comes once the fleet has flown 20 s of mission time.
  hexnav::dds::Participant p(79);
  hexnav::dds::Topic<hexnav_msg_SimClock> topic(p, hexnav::dds::profile::sim_clock());
  // In every partition: a fleet's clocks are each in their vehicle's (dds::fleet_clock_partition).
  hexnav::dds::Reader<hexnav_msg_SimClock> clocks(p, topic, hexnav::dds::profile::sim_clock(), "*");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "79"},
                  s.dir / "mission.log", dds_env());
  std::uint64_t tick = 0;
  const bool flew = eventually(
      [&] {
        clocks.take_each([&](const hexnav_msg_SimClock& c, const dds_sample_info_t& info) {
          if (info.valid_data && c.state == hexnav_msg_SIM_RUNNING) tick = std::max<std::uint64_t>(tick, c.tick);
        });
        return tick >= 200;
      },
      120s);
  INFO(s.logs() << mission.log());
  REQUIRE(flew);
  mission.signal(SIGINT);
  const auto st = mission.wait_exit(60s);
  REQUIRE(st.has_value());
  CHECK(*st != 0);  // interrupted: not every vehicle reached its goal
  const json m = summary(s.dir / "mission");
  // At least the 20 s seen on the clock (vehicle 1 launched at 0), at most the whole mission.
  const double flown = m.at("mission_time_s").get<double>();
  CHECK(flown >= 20.0);
  CHECK(flown < 277.0);
  // The printed report says the same, not "simulated 0.0 s".
  const std::string out = mission.log();
  const auto at = out.rfind("simulated ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(out.substr(at + 10)) == Approx(flown).margin(0.05));
}
