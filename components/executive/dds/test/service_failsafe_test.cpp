// Fail-safe flight over DDS (docs/executive.md#fail-safe-flight): an unanswered replan request is
// asked again and ends in a stated hold; ground-station commands (hexnav/flight_command) are
// applied and acknowledged in ExecutiveStatus, bad ones rejected with a reason and counted.
// Domains 120, 187, 188 and 190, one per case (no other test uses them).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "service_fixtures.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::test;

namespace {

// Mission 2 replaces Flying's mission 1: the open map with uav overrides.
void fly_mission_2(Flying& f, const std::vector<UavOverride>& uav) {
  Scenario s = f.world.scenario;
  s.uav = uav;
  f.peer.send_mission(2, s);
  f.peer.send_path(2, 1, f.world.path);
  f.status_when([](const hexnav_msg_ExecutiveStatus& st) { return st.mission_id == 2 && st.plan_id == 1; });
}

}  // namespace

TEST_CASE("a replan request never answered is asked again, then the executive holds replan_unanswered", "[executive][dds][failsafe]") {
  Flying f(120);
  fly_mission_2(f, {{"replan_timeout_s", 1.0, 1}, {"replan_retries", 1.0, 2}});
  LockstepSim sim(f.peer, 2, mission_config().limits, f.world.start_state());
  f.peer.set_plan_id(1);
  sim.step();
  f.peer.send_threat(3, f.world.path[1], 500.0);  // covers key node 1: a replan at once
  hexnav_msg_VelocityCommand cmd = sim.step();
  REQUIRE(cmd.replan_request_id == 1);
  REQUIRE(f.peer.wait_replan(1));
  // Nobody answers: after replan_timeout_s (10 ticks) request 2, the retry, then the stated hold.
  std::uint64_t asked_again_at = 0, held_at = 0;
  for (int i = 0; i < 60 && held_at == 0; ++i) {
    cmd = sim.step();
    if (cmd.replan_request_id == 2 && asked_again_at == 0) asked_again_at = sim.tick;
    if (cmd.reason == hexnav_msg_HOLD_REPLAN_UNANSWERED) held_at = sim.tick;
  }
  REQUIRE(asked_again_at > 0);
  REQUIRE(held_at > asked_again_at);
  CHECK(cmd.mode == hexnav_msg_MODE_HOLDING);
  const auto req = f.peer.wait_replan(2);
  REQUIRE(req);
  CHECK(req->reason == hexnav_msg_REPLAN_KEY_NODE_COVERED);
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.reason == hexnav_msg_HOLD_REPLAN_UNANSWERED; });
  CHECK(st.replan_retries == 1);
  CHECK(st.replans_unanswered == 1);
  CHECK(st.replans == 1);
}

TEST_CASE("flight commands: HOLD holds, RESUME flies on, NEW_GOAL asks for a path to it, ABORT ends, each acknowledged",
          "[executive][dds][failsafe][command]") {
  Flying f(187);
  LockstepSim sim(f.peer, 1, mission_config().limits, f.world.start_state());
  f.peer.set_plan_id(1);
  for (int i = 0; i < 5; ++i) sim.step();
  REQUIRE(sim.step().mode == hexnav_msg_MODE_FOLLOWING);

  f.peer.send_flight_command(10, hexnav_msg_FLIGHT_COMMAND_HOLD);
  auto ack = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.command_seq == 10; });
  CHECK(ack.command_accepted);
  CHECK(std::string(ack.command_reason).empty());
  const hexnav_msg_VelocityCommand held = sim.step();
  CHECK(held.mode == hexnav_msg_MODE_HOLDING);
  CHECK(held.reason == hexnav_msg_HOLD_COMMANDED);

  f.peer.send_flight_command(11, hexnav_msg_FLIGHT_COMMAND_RESUME);
  CHECK(f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.command_seq == 11; }).command_accepted);
  CHECK(sim.step().mode == hexnav_msg_MODE_FOLLOWING);

  const Vec2 goal = f.world.scenario.map.grid().center({9, 2});
  f.peer.send_flight_command(12, hexnav_msg_FLIGHT_COMMAND_NEW_GOAL, goal);
  CHECK(f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.command_seq == 12; }).command_accepted);
  const hexnav_msg_VelocityCommand asked = sim.step();
  CHECK(asked.replan_request_id == 1);
  CHECK(asked.reason == hexnav_msg_HOLD_REPLAN_PENDING);
  const auto req = f.peer.wait_replan(1);
  REQUIRE(req);
  CHECK(req->reason == hexnav_msg_REPLAN_NEW_GOAL);
  CHECK(req->has_goal);
  CHECK(req->goal_m.x_m == goal.x);
  CHECK(req->goal_m.y_m == goal.y);

  f.peer.send_flight_command(13, hexnav_msg_FLIGHT_COMMAND_ABORT);
  CHECK(f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.command_seq == 13; }).command_accepted);
  CHECK(sim.step().mode == hexnav_msg_MODE_ABORTED);
  // The flight is over: a RESUME is refused, with the reason.
  f.peer.send_flight_command(14, hexnav_msg_FLIGHT_COMMAND_RESUME);
  ack = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.command_seq == 14; });
  CHECK_FALSE(ack.command_accepted);
  CHECK(std::string(ack.command_reason) == "flight_command(vehicle 1, seq 14).kind: the flight has ended");
  CHECK(ack.commands_accepted == 4);
  CHECK(ack.commands_rejected == 1);
}

TEST_CASE("bad flight commands are rejected with the field and counted, the flight goes on", "[executive][dds][failsafe][command][bad-input]") {
  Flying f(188);
  LockstepSim sim(f.peer, 1, mission_config().limits, f.world.start_state());
  f.peer.set_plan_id(1);
  sim.step();
  const auto rejected = [&](std::uint64_t seq, const std::string& why) {
    const auto s = f.status_when([&](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == seq; });
    INFO("seq " << seq);
    CHECK_FALSE(s.command_accepted);
    CHECK(std::string(s.command_reason) == why);
    return s;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.peer.send_flight_command(5, hexnav_msg_FLIGHT_COMMAND_NEW_GOAL, {nan, 0.0});
  rejected(5, "flight_command(vehicle 1, seq 5).goal_m.x_m: not finite (got nan)");
  f.peer.send_flight_command(6, hexnav_msg_FLIGHT_COMMAND_NEW_GOAL, {-50000.0, 0.0});
  rejected(6, "flight_command(vehicle 1, seq 6).goal_m: is off the map");
  hexnav_msg_FlightCommand odd{};
  odd.vehicle_id = 1;
  odd.seq = 7;
  const std::int32_t nine = 9;
  std::memcpy(&odd.kind, &nine, sizeof nine);
  f.peer.send_raw_flight_command(odd);
  rejected(7, "flight_command(vehicle 1, seq 7).kind: unknown kind (ABORT, HOLD, RESUME, NEW_GOAL) (got 9)");
  // None of those moved the mark (seq 5-7 rejected): 4 is taken, then 3 is stale. (An ABORT
  // would be taken whatever its seq.)
  f.peer.send_flight_command(4, hexnav_msg_FLIGHT_COMMAND_HOLD);
  CHECK(f.status_when([](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == 4; }).command_accepted);
  f.peer.send_flight_command(3, hexnav_msg_FLIGHT_COMMAND_RESUME);
  const auto last = rejected(3, "flight_command(vehicle 1, seq 3).seq: not above the last command taken (stale or duplicate) (got 3)");
  CHECK(last.commands_rejected == 4);
  CHECK(last.commands_accepted == 1);
  CHECK(std::string(last.last_error) == last.command_reason);
  // The flight went on: holding, as the HOLD of seq 4 said.
  CHECK(sim.step().mode == hexnav_msg_MODE_HOLDING);
}

TEST_CASE("no command locks out the ground station: HOLD with seq 2^64-1 and a NaN goal with a huge seq are rejected, "
          "then RESUME and ABORT are taken",
          "[executive][dds][failsafe][command][security]") {
  Flying f(190);
  LockstepSim sim(f.peer, 1, mission_config().limits, f.world.start_state());
  f.peer.set_plan_id(1);
  sim.step();
  const std::uint64_t huge = 18446744073709551615ULL;
  f.peer.send_flight_command(huge, hexnav_msg_FLIGHT_COMMAND_HOLD);
  auto ack = f.status_when([&](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == huge; });
  CHECK_FALSE(ack.command_accepted);
  CHECK_THAT(std::string(ack.command_reason), Catch::Contains(".seq: too far ahead"));
  const std::uint64_t big = huge - 1;
  f.peer.send_flight_command(big, hexnav_msg_FLIGHT_COMMAND_NEW_GOAL, {std::numeric_limits<double>::quiet_NaN(), 0.0});
  ack = f.status_when([&](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == big; });
  CHECK_FALSE(ack.command_accepted);
  // hexnav command's own numbering (the clock in microseconds) still works.
  const auto now_us = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  f.peer.send_flight_command(now_us, hexnav_msg_FLIGHT_COMMAND_HOLD);
  CHECK(f.status_when([&](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == now_us; }).command_accepted);
  CHECK(sim.step().mode == hexnav_msg_MODE_HOLDING);
  f.peer.send_flight_command(now_us + 1, hexnav_msg_FLIGHT_COMMAND_RESUME);
  CHECK(f.status_when([&](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == now_us + 1; }).command_accepted);
  CHECK(sim.step().mode == hexnav_msg_MODE_FOLLOWING);
  // An ABORT with a stale seq is taken all the same.
  f.peer.send_flight_command(7, hexnav_msg_FLIGHT_COMMAND_ABORT);
  CHECK(f.status_when([&](const hexnav_msg_ExecutiveStatus& st) { return st.command_seq == 7; }).command_accepted);
  CHECK(sim.step().mode == hexnav_msg_MODE_ABORTED);
}
