// The loop's input stage (input_stage.hpp), sample by sample: flight commands and their marks, the
// accepted state sent again, lockstep's others, and writers not resolved. No domain.
#include "input_stage_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/input_stage.hpp"
#include "hexnav/executive/adapter/supervisor.hpp"
#include "peer.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::adapter;
using namespace hexnav::executive::input_test;

namespace {
hexnav_msg_FlightCommand flight_command(std::uint64_t seq, hexnav_msg_FlightCommandKind kind, Vec2 goal = {}) {
  hexnav_msg_FlightCommand c{};
  c.vehicle_id = 1;
  c.seq = seq;
  c.kind = kind;
  c.goal_m = {goal.x, goal.y};
  return c;
}
}  // namespace

TEST_CASE("input stage: no command locks out later ones: a rejected one or one too far ahead moves no mark, an ABORT is always taken",
          "[executive][input][command][security]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  s.path(1, 1, s.world.path);
  constexpr std::uint64_t wall = 1'766'000'000'000'000ULL;  // hexnav command's numbering: microseconds of the clock
  s.in.set_wall_us_for_test(wall);
  const auto accepted = [&](std::uint64_t seq) {
    INFO("seq " << seq << ": " << s.in.ack().reason.view());
    REQUIRE(s.in.ack().seq == seq);
    return s.in.ack().accepted;
  };
  // The attack: HOLD with the largest seq; a NaN goal with a huge seq inside no window either.
  s.in.offer_command(flight_command(18446744073709551615ULL, hexnav_msg_FLIGHT_COMMAND_HOLD), true);
  CHECK_FALSE(accepted(18446744073709551615ULL));
  CHECK_THAT(std::string(s.in.ack().reason.view()), Catch::Contains(".seq: too far ahead"));
  s.in.offer_command(flight_command(wall + 5, hexnav_msg_FLIGHT_COMMAND_NEW_GOAL, {kNaN, 0.0}), true);
  CHECK_FALSE(accepted(wall + 5));
  CHECK_THAT(std::string(s.in.ack().reason.view()), Catch::Contains("goal_m.x_m: not finite"));
  s.in.offer_command(flight_command(wall + kDefaultCommandSeqWindow + 1, hexnav_msg_FLIGHT_COMMAND_NEW_GOAL, {kNaN, 0.0}), true);
  CHECK_FALSE(accepted(wall + kDefaultCommandSeqWindow + 1));
  // Neither moved the mark: a HOLD and a RESUME numbered by the clock are taken.
  s.in.offer_command(flight_command(wall + 1, hexnav_msg_FLIGHT_COMMAND_HOLD), true);
  CHECK(accepted(wall + 1));
  s.in.offer_command(flight_command(wall + 2, hexnav_msg_FLIGHT_COMMAND_RESUME), true);
  CHECK(accepted(wall + 2));
  // The window's end follows the last seq taken; a stale HOLD stays stale.
  s.in.offer_command(flight_command(wall + 2, hexnav_msg_FLIGHT_COMMAND_HOLD), true);
  CHECK_FALSE(accepted(wall + 2));
  CHECK_THAT(std::string(s.in.ack().reason.view()), Catch::Contains("not above the last command taken"));
  // With a window of 10: seq 13 above 2 + 10 and above the clock + 10 is too far ahead.
  s.in.set_command_seq_window(10);
  s.in.set_wall_us_for_test(1);
  s.in.offer_command(flight_command(wall + 13, hexnav_msg_FLIGHT_COMMAND_HOLD), true);
  CHECK_FALSE(accepted(wall + 13));
  s.in.offer_command(flight_command(wall + 12, hexnav_msg_FLIGHT_COMMAND_HOLD), true);
  CHECK(accepted(wall + 12));
  // An ABORT, stale or far ahead, is taken: the flight ends.
  s.in.offer_command(flight_command(3, hexnav_msg_FLIGHT_COMMAND_ABORT), true);
  CHECK(accepted(3));
  CHECK(s.in.counters().commands_accepted == 4);
  CHECK(s.in.counters().commands_rejected == 5);
  REQUIRE(s.in.mission() != nullptr);
  CHECK(s.in.mission()->exec->counters().commands_accepted == 4);
}

TEST_CASE("input stage: an ABORT with the largest seq is taken and moves no mark", "[executive][input][command][security]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  s.path(1, 1, s.world.path);
  s.in.set_wall_us_for_test(1000);
  s.in.offer_command(flight_command(18446744073709551615ULL, hexnav_msg_FLIGHT_COMMAND_ABORT), true);
  CHECK(s.in.ack().accepted);
  // The flight has ended (the core's answer), but not because of a stale seq.
  s.in.offer_command(flight_command(1001, hexnav_msg_FLIGHT_COMMAND_RESUME), true);
  CHECK_FALSE(s.in.ack().accepted);
  CHECK_THAT(std::string(s.in.ack().reason.view()), Catch::EndsWith("kind: the flight has ended"));
}

TEST_CASE("input stage: the accepted state sent again is no news, the same seq with other fields is still rejected", "[executive][input]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  const hexnav_msg_VehicleState st = s.state(4, 400'000'000);
  s.in.offer_state(st, true);
  REQUIRE(s.in.state_seq() == 4);
  s.in.offer_state(st, true);  // lockstep's hand-over: the tick's state again
  s.in.offer_state(st, true);
  CHECK(s.in.counters().rejected_states == 0);
  CHECK(s.in.taken().repeats == 2);
  hexnav_msg_VehicleState changed = st;
  changed.x_m += 1.0;  // seq 4 again, other content: not a repeat
  s.in.offer_state(changed, true);
  CHECK(s.in.counters().rejected_states == 1);
  CHECK(s.in.state().position_m.x == st.x_m);
}

TEST_CASE("input stage: in lockstep the others are exactly the vehicles the clock names", "[executive][input][fleet]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  s.in.set_time(20, 2.0);
  for (std::uint32_t id : {2U, 3U, 4U}) {
    hexnav_msg_VehicleState m = s.state(1, 2'000'000'000);
    m.vehicle_id = id;
    m.x_m = 100.0 * id;
    s.in.offer_state(m, true);
  }
  REQUIRE(s.in.others(2.0).size() == 3);  // no clock yet: every vehicle heard of
  ClockTick c;
  c.sky[0] = {4, 1};
  c.sky[1] = {2, 1};
  c.sky_count = 2;  // vehicle 3 has landed: its disposal may never come to a best-effort reader
  s.in.set_sky(c);
  const auto o = s.in.others(2.0);
  REQUIRE(o.size() == 2);
  CHECK(o[0].id == 2);
  CHECK(o[1].id == 4);
  c.sky_count = 0;  // alone in the sky
  s.in.set_sky(c);
  CHECK(s.in.others(2.0).empty());
  const SeenInputs seen = s.in.seen();
  CHECK(seen.others_count == 3);  // what was taken, for the sync: all three
}

TEST_CASE("input stage: in lockstep the others' states come in the clock, checked as samples are", "[executive][input][fleet]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  s.in.set_time(20, 2.0);
  ClockTick c;
  // No state sample of any other vehicle was taken: the clock's sky alone brings them.
  c.sky[0] = {3, 20, 2'000'000'000, 700.0, 710.0, 0.5, 12.0, 0.01};
  c.sky[1] = {2, 20, 2'000'000'000, 300.0, 310.0, -0.5, 11.0, 0.0};
  c.sky[2] = {4, 0};  // its state withheld this tick: nothing of it to take
  c.sky_count = 3;
  s.in.set_sky(c);
  auto o = s.in.others(2.0);
  REQUIRE(o.size() == 2);
  CHECK(o[0].id == 2);  // in id order
  CHECK(o[0].state.position_m.x == 300.0);
  CHECK(o[0].state.position_m.y == 310.0);
  CHECK(o[0].state.heading_rad == -0.5);
  CHECK(o[0].state.v_mps == 11.0);
  CHECK(o[1].id == 3);
  CHECK(o[1].state.position_m.x == 700.0);
  CHECK(o[1].state.omega_radps == 0.01);
  CHECK(s.in.counters().rejected_states == 0);
  // The next tick: vehicle 2's state moves on; a non-finite one of vehicle 3 is rejected, named
  // and counted, and vehicle 3 keeps its last good state.
  s.in.set_time(21, 2.1);
  c.sky[0] = {3, 21, 2'100'000'000, std::numeric_limits<double>::quiet_NaN(), 710.0, 0.5, 12.0, 0.01};
  c.sky[1] = {2, 21, 2'100'000'000, 301.0, 310.0, -0.5, 11.0, 0.0};
  s.in.set_sky(c);
  o = s.in.others(2.1);
  REQUIRE(o.size() == 2);
  CHECK(o[0].state.position_m.x == 301.0);
  CHECK(o[1].state.position_m.x == 700.0);
  CHECK(s.in.counters().rejected_states == 1);
  CHECK(std::string(s.in.last_state_error().view()).find("vehicle 3") != std::string::npos);
  CHECK(std::string(s.in.last_state_error().view()).find("x_m") != std::string::npos);
}

// docs/security.md#vehicles-are-separated: the loop never looks a writer up. A sample of a writer
// its reader's table does not know (the listener's look-up failed, or more than 64 writers at
// once) is rejected, counted apart from forgeries (unresolved()); a writer-gone notice is
// the reader's own and passes.
TEST_CASE("input stage: a sample of a writer not resolved is rejected, never looked up on the loop", "[executive][input][security]") {
  Stage s;
  s.in.check_writers(true);
  dds::WriterPartitions never_resolved;
  dds_sample_info_t info{};
  info.valid_data = true;
  info.instance_state = DDS_IST_ALIVE;
  info.publication_handle = 4242;
  CHECK_FALSE(s.in.writer_speaks_for(never_resolved, info, "vehicle_state", dds::WriterPartitions::Prefix::vehicle, 1));
  CHECK(s.in.unresolved() == 1);
  CHECK(s.in.forged() == 0);
  CHECK(never_resolved.lookups() == 0);
  CHECK_FALSE(s.in.writer_speaks_for(never_resolved, info, "threat_report", dds::WriterPartitions::Prefix::source, 7));
  CHECK(s.in.unresolved() == 2);
  dds_sample_info_t gone{};
  gone.valid_data = false;
  gone.instance_state = DDS_IST_NOT_ALIVE_NO_WRITERS;
  CHECK(s.in.writer_speaks_for(never_resolved, gone, "vehicle_state", dds::WriterPartitions::Prefix::vehicle, 1));
  CHECK(s.in.unresolved() == 2);
}
