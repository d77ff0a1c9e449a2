// Fleets over DDS (docs/hil-sim.md#fleets). Lockstep: hexnav fly's fleet, byte for byte.: one planner, one executive per vehicle, one simulator
// flying every vehicle, as separate processes on loopback (every case on its own DDS domain).
#include <catch2/catch.hpp>

#include "fleet_checks.hpp"

using namespace hexnav::test;
using nlohmann::json;


TEST_CASE("a lockstep fleet over DDS (one executive per vehicle) flies hexnav fly's fleet byte for byte", "[dds][fleet]") {
  Services s(75);
  const std::string scen = scenario("fleet-corridor-2");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "75", "--keep-logs"},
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


TEST_CASE("a lockstep four-vehicle crossing over DDS flies hexnav fly's fleet byte for byte", "[dds][fleet]") {
  Services s(78);
  const std::string scen = scenario("fleet-cross-4");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "78"},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(fleet_logs(s, s.dir / "mission" / "logs", 4));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  CHECK_FALSE(fs::exists(s.dir / "mission" / "logs"));  // a clean run keeps no logs
  check_same_fleet(s.dir / "mission", fly_fleet(s, scen));
}
