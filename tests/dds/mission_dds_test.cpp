// The DDS flight system end to end: hexnav's three services as separate processes on loopback
// (every case on its own DDS domain), driven and observed the way users drive them. What each
// case asserts is in its name (issue: "DDS integration tests").
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "hexnav/common/scenario_file.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "process.hpp"
#include "services.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using hexnav::test::Process;
using hexnav::test::read_text;
using hexnav::test::TempDir;
using nlohmann::json;

using namespace hexnav::test;


TEST_CASE("hexnav mission flies the default scenario over DDS with the trajectory hexnav fly flies", "[dds][mission][plain]") {
  Services s(test_domain(61, 210));
  const std::string scen = scenario("terrain-30-popups");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", std::to_string(s.domain)},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(s.logs() << read_text(s.dir / "mission" / "logs" / "executive.log"));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  check_same_flight(s.dir / "mission", s.fly(scen));
  for (const char* f : {"flight.svg", "speed.svg", "turn_rate.svg"}) CHECK(fs::exists(s.dir / "mission" / f));
}

TEST_CASE("a true vehicle turning 20 % slower than the executive believes: hexnav mission flies hexnav fly's flight, the clamps counted alike",
          "[dds][mission][truth]") {
  Services s(209);
  // terrain-20-popups with true_vehicle: (docs/scenarios.md#the-true-vehicle): the simulator's
  // vehicle turns at 16 deg/s, the executive (uav:, the defaults) believes 20.
  const fs::path scen = s.dir / "truth.yaml";
  {
    std::ofstream f(scen);
    f << read_text(scenario("terrain-20-popups")) << "true_vehicle:\n  omega_max_degps: 16\n";
  }
  Process mission(bin("hexnav"), {"mission", scen.string(), "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "209"},
                  s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(s.logs() << read_text(s.dir / "mission.log"));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const fs::path fly = s.fly(scen.string());
  check_same_flight(s.dir / "mission", fly);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("vehicle_clamps").get<long>() > 0);
  CHECK(m.at("vehicle_clamps") == summary(fly).at("vehicle_clamps"));
  CHECK(m.at("true_vehicle").at("omega_max_degps") == 16.0);
}

TEST_CASE("a lockstep mission with a replan over DDS gives hexnav fly's trajectory", "[dds][mission]") {
  Services s(62);
  const std::string scen = scenario("terrain-20-popups");
  auto planner = s.planner();
  auto exec = s.executive();
  auto sim = s.sim(scen);
  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("replans") == 1);
  check_same_flight(s.dir / "mission", s.fly(scen));
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}

// Domain 208.
TEST_CASE("a mission's own replan_deadline_ms reaches the planner and each answer's certificate reaches summary.json",
          "[dds][mission][anytime]") {
  Services s(208);
  const std::string scen = scenario("terrain-20-popups");  // one replan
  auto planner = s.planner();  // its own default: no deadline (--replan-deadline-ms 0)
  auto exec = s.executive();
  // The mission's budget passes before any ant walks: the replan answers the exact path, with
  // deadline_hit and gap 0 (docs/mission-planner.md#anytime-replans), however loaded the machine.
  auto sim = s.sim(scen, {"--replan-deadline-ms", "1e-6"});
  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("reached") == true);
  CHECK(m.at("violations") == 0);
  const json& events = m.at("replan_events");
  REQUIRE(events.size() == 1);
  CHECK(events[0].at("ok") == true);
  CHECK(events[0].at("deadline_hit") == true);
  CHECK(events[0].at("gap_pct") == 0.0);
  CHECK_THAT(read_text(s.dir / "planner.log"), Catch::Contains("replans within 1e-06 ms"));
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}

TEST_CASE("an executive started after the planner published the path still gets it and flies", "[dds][mission][late-join]") {
  Services s(63);
  const std::string scen = scenario("u-trap-20");
  auto planner = s.planner();
  auto sim = s.sim(scen, {"--start-timeout", "60"});

  // Watch the path appear before any executive exists.
  auto dom = hexnav::dds::open_domain(s.domain);
  hexnav::dds::Participant p(s.domain);
  hexnav::dds::Topic<hexnav_msg_GlobalPath> topic(p, hexnav::dds::profile::global_path());
  hexnav::dds::Reader<hexnav_msg_GlobalPath> paths(p, topic, hexnav::dds::profile::global_path());
  const bool published = eventually(
      [&] {
        paths.take_latest();
        return paths.has_latest() && paths.latest().plan_id == 1 && paths.latest().status == hexnav_msg_PLAN_OK;
      },
      60s);
  INFO(s.logs());
  REQUIRE(published);
  // The simulator has the plan too and now waits for an executive (it says so), still running.
  REQUIRE(sim->wait_for_log("waiting for the executive", 60s));
  REQUIRE(sim->running());

  auto exec = s.executive();
  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  check_same_flight(s.dir / "mission", s.fly(scen));
}

TEST_CASE("killing the planner mid-flight and restarting it loses nothing", "[dds][mission][restart]") {
  Services s(64);
  const std::string scen = scenario("terrain-20-popups");  // replans once, at t = 207 s
  auto planner = s.planner();
  auto exec = s.executive();
  auto sim = s.sim(scen);

  auto dom = hexnav::dds::open_domain(s.domain);
  hexnav::dds::Participant p(s.domain);
  hexnav::dds::Topic<hexnav_msg_SimClock> ct(p, hexnav::dds::profile::sim_clock());
  hexnav::dds::Reader<hexnav_msg_SimClock> clock(p, ct, hexnav::dds::profile::sim_clock());
  // Kill it once the flight is under way (the clock runs), before its replan.
  const bool flying = eventually(
      [&] {
        clock.take_latest();
        return clock.has_latest() && clock.latest().tick > 10;
      },
      120s);
  INFO(s.logs());
  REQUIRE(flying);
  planner->signal(SIGKILL);
  REQUIRE(planner->wait_exit(10s).has_value());
  // The mission reaches its replan with no planner alive: the executive's request is out (and,
  // durable, waits for whoever serves it) before the second planner starts.
  hexnav::dds::Topic<hexnav_msg_ReplanRequest> rt(p, hexnav::dds::profile::replan_request());
  hexnav::dds::Reader<hexnav_msg_ReplanRequest> requests(p, rt, hexnav::dds::profile::replan_request());
  const bool asked = eventually(
      [&] {
        requests.take_latest();
        return requests.has_latest() && requests.latest().request_id == 1;
      },
      120s);
  INFO(s.logs());
  REQUIRE(asked);
  REQUIRE(sim->running());
  auto planner2 = s.planner("planner2.log");

  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json m = summary(s.dir / "mission");
  CHECK(m.at("replans") == 1);
  CHECK(m.at("reached") == true);
  check_same_flight(s.dir / "mission", s.fly(scen));
}

TEST_CASE("withholding the state stream makes the executive hold within its timeout and resume after", "[dds][mission][stale]") {
  Services s(65);
  const std::string scen = scenario("u-trap-20");
  auto planner = s.planner();
  auto exec = s.executive();
  auto sim = s.sim(scen, {"--withhold-state", "100:110"});
  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);  // it still reaches the goal
  const auto rows = modes(s.dir / "mission" / "trajectory.csv");
  REQUIRE(rows.size() > 1200);
  int before = 0, held = 0, not_held = 0, after = 0;
  for (const CsvRow& r : rows) {
    if (r.t_s > 90 && r.t_s < 100 && r.mode == "following") ++before;
    // The last state is stamped 99.9 s; 0.35 s later (state_timeout_s) it is stale, and the
    // command of that tick is recorded one period on.
    if (r.t_s >= 100.55 && r.t_s <= 109.95) (r.mode == "holding" ? held : not_held) += 1;
    if (r.t_s > 90 && r.t_s < 100 && r.mode == "holding") ++not_held;
    if (r.t_s > 112 && r.t_s < 130 && (r.mode == "following" || r.mode == "avoiding")) ++after;
  }
  CHECK(before > 90);
  CHECK(held >= 90);  // every period from 100.6 s to 109.9 s
  CHECK(not_held == 0);
  CHECK(after > 170);
}

TEST_CASE("samples with NaN, infinities or out-of-range fields are rejected and counted while the loop goes on",
          "[dds][mission][bad-input]") {
  Services s(66);
  auto planner = s.planner();
  auto exec = s.executive({"--realtime"});

  auto dom = hexnav::dds::open_domain(s.domain);
  using namespace hexnav::dds;
  Participant p(s.domain);
  Topic<hexnav_msg_MissionRequest> mt(p, profile::mission_request());
  Writer<hexnav_msg_MissionRequest> missions(p, mt, profile::mission_request());
  Topic<hexnav_msg_VehicleState> st(p, profile::vehicle_state());
  Writer<hexnav_msg_VehicleState> states(p, st, profile::vehicle_state());
  Topic<hexnav_msg_ThreatReport> tt(p, profile::threat_report());
  Writer<hexnav_msg_ThreatReport> threats(p, tt, profile::threat_report());
  Topic<hexnav_msg_VelocityCommand> ct(p, profile::velocity_command());
  Reader<hexnav_msg_VelocityCommand> commands(p, ct, profile::velocity_command());
  Topic<hexnav_msg_ExecutiveStatus> xt(p, profile::executive_status());
  Reader<hexnav_msg_ExecutiveStatus> status(p, xt, profile::executive_status());
  Topic<hexnav_msg_GlobalPath> gt(p, profile::global_path());
  Reader<hexnav_msg_GlobalPath> paths(p, gt, profile::global_path());
  REQUIRE(missions.wait_for_readers(2, DDS_SECS(30)));  // planner and executive
  REQUIRE(states.wait_for_readers(1, DDS_SECS(30)));

  // A bad mission first: the planner answers it with a rejection naming the field.
  Sample<hexnav_msg_MissionRequest> bad;
  bad->vehicle_id = 1;
  bad->mission_id = 41;
  const hexnav::Result<hexnav::Scenario> utrap = hexnav::load_scenario(scenario("u-trap-20"));
  REQUIRE(utrap);
  REQUIRE_FALSE(set_scenario_fields(*bad, *utrap));
  bad->rows = 1;  // a grid of one row
  REQUIRE(missions.write(*bad) == DDS_RETCODE_OK);
  const bool rejected = eventually(
      [&] {
        paths.take_latest();
        return paths.has_latest() && paths.latest().mission_id == 41;
      },
      30s);
  INFO(s.logs());
  REQUIRE(rejected);
  CHECK(paths.latest().status == hexnav_msg_PLAN_REJECTED);
  CHECK_THAT(std::string(paths.latest().reason), Catch::Contains("mission_request(vehicle 1, mission 41).rows: must be in 2..4096, got 1"));
  // The executive rejects it as well. Wait for its status to count that before the good mission
  // goes out: the request topic keeps the last sample only, and a good one written earlier can
  // replace the bad one before the executive has taken it.
  const auto status_now = [&]() -> const hexnav_msg_ExecutiveStatus& {
    status.take_latest();
    return status.latest();
  };
  REQUIRE(eventually([&] { return status.take_latest() >= 0 && status.has_latest() && status.latest().rejected_missions == 1; },
                     30s));
  // Its reason reaches the status a tick later (the loop takes it from the supervisor).
  CHECK(eventually([&] { return std::string(status_now().last_error).find("mission_request(vehicle 1, mission 41).rows") != std::string::npos; }, 10s));

  // Then a good one, which both fly.
  Sample<hexnav_msg_MissionRequest> good;
  good->vehicle_id = 1;
  good->mission_id = 42;
  good->seed = 1;
  REQUIRE_FALSE(set_scenario_fields(*good, *utrap));
  REQUIRE(missions.write(*good) == DDS_RETCODE_OK);
  REQUIRE(eventually([&] { return status.take_latest() >= 0 && status.has_latest() && status.latest().mission_id == 42 &&
                                  status.latest().plan_id == 1; },
                     60s));
  CHECK(status_now().rejected_missions == 1);  // the good one is not

  hexnav_msg_VehicleState good_state{};
  good_state.vehicle_id = 1;
  good_state.x_m = 0;
  good_state.y_m = 0;
  good_state.heading_rad = 0.7;
  good_state.v_mps = 20;
  uint64_t seq = 0;
  // The executive takes the newest state each 100 ms tick (keep-last 1): the next sample goes out
  // only once this one was taken, seen in what the executive publishes (a command answering a
  // good state, the status counting a bad one).
  const auto send_good = [&](hexnav_msg_VehicleState s2) {
    s2.seq = ++seq;
    REQUIRE(states.write(s2) == DDS_RETCODE_OK);
    INFO("good state seq " << seq);
    REQUIRE(eventually([&] { return commands.take_latest() >= 0 && commands.has_latest() && commands.latest().state_seq == seq; },
                       10s));
  };
  // Good states keep coming while we look (without them it would hold, stale, after 0.35 s).
  const auto following = [&] {
    return eventually(
        [&] {
          send_good(good_state);
          return status_now().mode == hexnav_msg_MODE_FOLLOWING;
        },
        10s);
  };
  for (int i = 0; i < 5; ++i) send_good(good_state);
  REQUIRE(following());

  const uint64_t rejected0 = status_now().rejected_states;
  uint64_t bad_sent = 0;
  // Each bad sample is counted once, and the status's last error names it and its field.
  const auto send_bad = [&](hexnav_msg_VehicleState s2, bool next_seq, const char* field) {
    if (next_seq) s2.seq = ++seq;
    REQUIRE(states.write(s2) == DDS_RETCODE_OK);
    ++bad_sent;
    INFO("bad state seq " << s2.seq << ", field " << field);
    // "vehicle_state(vehicle 1, seq N).FIELD: why": this sample, this field.
    const std::string named = "seq " + std::to_string(s2.seq) + ")." + field + ":";
    REQUIRE(eventually(
        [&] {
          return status_now().rejected_states >= rejected0 + bad_sent &&
                 std::string(status_now().last_error).find(named) != std::string::npos;
        },
        10s));
    CHECK(status_now().rejected_states == rejected0 + bad_sent);
  };
  auto nan_x = good_state;
  nan_x.x_m = std::nan("");
  auto inf_v = good_state;
  inf_v.v_mps = INFINITY;
  auto neg_v = good_state;
  neg_v.v_mps = -5;
  auto wild_heading = good_state;
  wild_heading.heading_rad = 10;
  auto far_away = good_state;
  far_away.x_m = 1e9;
  send_bad(nan_x, true, "x_m");
  send_bad(inf_v, true, "v_mps");
  send_bad(neg_v, true, "v_mps");
  send_bad(wild_heading, true, "heading_rad");
  send_bad(far_away, true, "x_m");
  // A stale sequence number (not above the last accepted one).
  auto old = good_state;
  old.seq = 1;
  send_bad(old, false, "seq");

  hexnav_msg_ThreatReport t{};
  t.source_id = 1;
  t.threat_id = 3;
  t.radius_m = std::nan("");
  t.generation = 1;
  REQUIRE(threats.write(t) == DDS_RETCODE_OK);

  const bool counted = eventually([&] { return status_now().rejected_threats >= 1; }, 10s);
  INFO("rejected states " << status_now().rejected_states - rejected0 << ", threats " << status_now().rejected_threats
                          << ", last error: " << status_now().last_error);
  REQUIRE(counted);
  CHECK(status_now().rejected_threats == 1);
  CHECK(status_now().rejected_states == rejected0 + 6);
  CHECK(eventually([&] { return std::string(status_now().last_error).find("radius_m") != std::string::npos; }, 10s));

  // The loop went on: commands keep coming, and good states are flown again.
  commands.take_latest();
  const uint64_t cmd0 = commands.has_latest() ? commands.latest().seq : 0;
  for (int i = 0; i < 5; ++i) send_good(good_state);
  REQUIRE(eventually([&] {
    return commands.take_latest() >= 0 && commands.has_latest() && commands.latest().seq > cmd0 + 3 &&
           commands.latest().state_seq == seq;
  }, 10s));
  CHECK(std::isfinite(commands.latest().v_mps));
  CHECK(following());
  CHECK(exec->running());
  CHECK(planner->running());
  CHECK(exec->stop() == 0);
  CHECK(planner->stop() == 0);
}
