// Fail-safe flight end to end (docs/hil-sim.md#command-loss-fail-safe, docs/executive.md#fail-safe-flight):
// the executive SIGKILLed at random ticks of a real-time flight and restarted, and ground-station
// commands through `hexnav command`. Domains 67 and 68.
#include <signal.h>

#include <fstream>
#include <random>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "services.hpp"

using namespace hexnav::test;

namespace {

// A small zig-zag map: 9 key nodes, ~163 s of flight (16 s of wall time at 10x).
constexpr const char* kZigZag = R"(name: failsafe-10
grid:
  layout: hex
  rows: 10
  cols: 10
  spacing_m: 600
  map: |
    .........G
    ..........
    ..........
    ######....
    ..........
    ..........
    ....######
    ..........
    ..........
    S.........
start: [0, 0]
goal: [9, 9]
)";

std::string write_zigzag(const fs::path& dir) {
  const fs::path p = dir / "failsafe-10.yaml";
  std::ofstream(p) << kZigZag;
  return p.string();
}

}  // namespace

TEST_CASE("the executive SIGKILLed at random ticks of a real-time flight and restarted: the vehicle holds, resumes, arrives",
          "[dds][mission][restart][failsafe]") {
  Services s(67);
  const std::string scen = write_zigzag(s.dir.path());
  // The command's DDS deadline QoS offered and requested (the wall-clock check backs it up).
  const std::vector<std::string> rt{"--realtime", "--speed", "10", "--deadline-qos"};
  auto planner = s.planner();
  auto exec = s.executive(rt);
  auto sim = s.sim(scen, rt);

  auto dom = hexnav::dds::open_domain(s.domain);
  hexnav::dds::Participant p(s.domain);
  hexnav::dds::Topic<hexnav_msg_SimClock> ct(p, hexnav::dds::profile::sim_clock());
  hexnav::dds::Reader<hexnav_msg_SimClock> clock(p, ct, hexnav::dds::profile::sim_clock());
  const auto tick_now = [&] {
    clock.take_latest();
    return clock.has_latest() && clock.latest().state == hexnav_msg_SIM_RUNNING ? static_cast<long>(clock.latest().tick) : -1L;
  };
  // Two kills at random ticks (printed to reproduce), one in each half of the flight.
  std::random_device rd;
  std::mt19937 rng(rd());
  const std::vector<long> at{std::uniform_int_distribution<long>(150, 650)(rng), std::uniform_int_distribution<long>(800, 1300)(rng)};
  INFO("kill ticks " << at[0] << ", " << at[1]);
  std::vector<double> killed_s;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const bool reached = eventually([&] { return tick_now() >= at[i]; }, 120s);
    INFO(s.logs());
    REQUIRE(reached);
    exec->signal(SIGKILL);
    REQUIRE(exec->wait_exit(10s).has_value());
    const long killed_tick = tick_now();
    killed_s.push_back(0.1 * static_cast<double>(killed_tick));
    // The simulator must fly 1 s (10 periods, three times the 0.3 s command deadline) without
    // commands before the executive comes back: a restart faster than that, or a simulator starved
    // by a loaded machine and catching up after it, would hide the fail-safe this test is about.
    const bool flown_without = eventually([&] { return tick_now() >= killed_tick + 10; }, 60s);
    INFO(s.logs());
    REQUIRE(flown_without);
    exec = s.executive(rt, "executive" + std::to_string(i + 2) + ".log");
  }
  const auto st = sim->wait_exit(180s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);  // reached with 0 violations
  const json m = summary(s.dir / "mission");
  CHECK(m.at("reached") == true);
  CHECK(m.at("violations") == 0);
  const json& fs = m.at("dds").at("failsafe");
  CHECK(fs.at("events").get<int>() >= 2);

  // After each kill the vehicle flies its own hold (recorded as holding) within the deadline
  // (0.3 s simulated) plus the skew of reading the clock, then follows again.
  const auto rows = modes(s.dir / "mission" / "trajectory.csv");
  for (double k : killed_s) {
    INFO("killed at t " << k << " s");
    bool held = false, resumed = false;
    for (const CsvRow& r : rows) {
      if (r.t_s >= k - 1.0 && r.t_s <= k + 1.5 && r.mode == "holding") held = true;
      if (held && r.t_s > k && (r.mode == "following" || r.mode == "avoiding")) resumed = true;
    }
    CHECK(held);
    CHECK(resumed);
  }
  // Resumed at the next key node, not from the start: flying back to key node 1 would add
  // minutes; each restart costs its hold (a few simulated seconds).
  const json f = summary(s.fly(scen));
  CHECK(m.at("total_time_s").get<double>() < f.at("total_time_s").get<double>() + 30.0 * static_cast<double>(at.size()));
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}

TEST_CASE("hexnav command: HOLD, RESUME and a bad NEW_GOAL reach a flying executive and are answered", "[dds][mission][command]") {
  Services s(68);
  const std::string scen = write_zigzag(s.dir.path());
  const std::vector<std::string> rt{"--realtime", "--speed", "10"};
  auto planner = s.planner();
  auto exec = s.executive(rt);
  auto sim = s.sim(scen, rt);
  auto dom = hexnav::dds::open_domain(s.domain);
  hexnav::dds::Participant p(s.domain);
  hexnav::dds::Topic<hexnav_msg_ExecutiveStatus> xt(p, hexnav::dds::profile::executive_status());
  hexnav::dds::Reader<hexnav_msg_ExecutiveStatus> status(p, xt, hexnav::dds::profile::executive_status());
  const bool flying = eventually(
      [&] {
        status.take_latest();
        return status.has_latest() && status.latest().plan_id == 1;
      },
      60s);
  INFO(s.logs());
  REQUIRE(flying);
  const auto command = [&](std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), "command");
    for (const std::string& a : {std::string("--domain"), std::to_string(s.domain), std::string("--timeout"), std::string("20")}) args.push_back(a);
    Process c(bin("hexnav"), args, s.dir / log, dds_env());
    const auto code = c.wait_exit(60s);
    REQUIRE(code.has_value());
    return std::make_pair(*code, read_text(s.dir / log));
  };
  const auto hold = command({"hold", "--seq", "1"}, "hold.log");
  CHECK(hold.first == 0);
  CHECK_THAT(hold.second, Catch::Contains("hold (seq 1) accepted"));
  const auto bad = command({"new-goal", "--goal", "-1e6", "0", "--seq", "2"}, "goal.log");
  CHECK(bad.first == 1);
  CHECK_THAT(bad.second, Catch::Contains("rejected: flight_command(vehicle 1, seq 2).goal_m: is off the map"));
  // The rejected seq 2 moved nothing: 1 is the mark, so seq 1 again is stale.
  const auto stale = command({"resume", "--seq", "1"}, "stale.log");
  CHECK(stale.first == 1);
  CHECK_THAT(stale.second, Catch::Contains("stale or duplicate"));
  const auto resume = command({"resume", "--seq", "3"}, "resume.log");
  CHECK(resume.first == 0);
  const auto st = sim->wait_exit(180s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);  // held, resumed, arrived
  bool held = false;
  for (const CsvRow& r : modes(s.dir / "mission" / "trajectory.csv")) held = held || r.mode == "holding";
  CHECK(held);
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}
