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

TEST_CASE("a lockstep fleet whose executive is killed mid-mission: that vehicle holds (its fail-safe), the others fly on and arrive",
          "[dds][fleet][dead]") {
  Services s(84);
  const std::string scen = scenario("fleet-cross-4");
  auto planner = s.planner();
  std::vector<std::unique_ptr<Process>> execs;
  for (int id = 1; id <= 4; ++id) {
    execs.push_back(s.executive({"--lockstep", "--vehicle-id", std::to_string(id)}, "executive-" + std::to_string(id) + ".log"));
  }
  auto sim = s.sim(scen);
  // The clocks, read here: vehicle 2's executive is killed once its vehicle has flown 30 s.
  auto dom = hexnav::dds::open_domain(s.domain);
  hexnav::dds::Participant p(s.domain);
  hexnav::dds::Topic<hexnav_msg_SimClock> ct(p, hexnav::dds::profile::sim_clock());
  // In every partition: a fleet's clocks are each in their vehicle's (dds::fleet_clock_partition).
  hexnav::dds::Reader<hexnav_msg_SimClock> clocks(p, ct, hexnav::dds::profile::sim_clock(), "*");
  const bool flying = eventually(
      [&] {
        bool far = false;
        clocks.take_each([&](const hexnav_msg_SimClock& c, const dds_sample_info_t& info) {
          if (info.valid_data && c.vehicle_id == 2 && c.state == hexnav_msg_SIM_RUNNING && c.tick >= 300) far = true;
        });
        return far;
      },
      120s);
  INFO(fleet_logs(s, s.dir.path(), 4) << "---- sim\n" << sim->log());
  REQUIRE(flying);
  execs[1]->signal(SIGKILL);  // by its PID
  REQUIRE(execs[1]->wait_exit(10s).has_value());
  // The simulator stops waiting for it within a few missed deadlines, not at the step timeout
  // three times over: the mission goes on and ends once the others have arrived.
  const auto st = sim->wait_exit(300s);
  REQUIRE(st.has_value());
  CHECK(*st == 1);  // not every vehicle reached its goal
  const json m = summary(s.dir / "mission");
  for (const auto& v : m.at("vehicles")) {
    INFO("vehicle " << v.at("id") << ": " << v.at("end_reason"));
    if (v.at("id") == 2) {
      CHECK(v.at("reached") == false);
      CHECK(v.at("end_reason") == "the executive of vehicle 2 is not responding");
    } else {
      CHECK(v.at("reached") == true);
    }
  }
  CHECK(m.at("separation_violations") == 0);
  CHECK(m.at("violations") == 0);
  CHECK(m.at("dds").at("step_timeouts") == 1);  // vehicle 2 lost once, then not waited for
  CHECK(m.at("dds").at("failsafe").at("events") == 1);
  // Vehicle 2's record: flying, then the fail-safe's hold (holding) down to its hold speed, at rest.
  const std::string csv = read_text(s.dir / "mission" / "vehicle-2" / "trajectory.csv");
  std::vector<std::string> rows;
  for (std::size_t a = 0, b; a < csv.size(); a = b + 1) {
    b = csv.find('\n', a);
    if (b == std::string::npos) b = csv.size();
    if (b > a) rows.push_back(csv.substr(a, b - a));
  }
  REQUIRE(rows.size() > 300);
  CHECK(rows[300].find(",following,") != std::string::npos);
  const std::string& last = rows.back();
  CHECK(last.find(",holding,") != std::string::npos);
  // t_s,x_m,y_m,heading_rad,v_mps,...: at rest (v_min 0).
  std::vector<std::string> cols;
  for (std::size_t a = 0, b; a <= last.size(); a = b + 1) {
    b = last.find(',', a);
    if (b == std::string::npos) b = last.size();
    cols.push_back(last.substr(a, b - a));
  }
  REQUIRE(cols.size() > 4);
  CHECK(std::stod(cols[4]) == Approx(0.0).margin(1e-6));
  CHECK(planner->stop() == 0);
  for (int i : {0, 2, 3}) CHECK(execs[static_cast<std::size_t>(i)]->stop() == 0);
}
