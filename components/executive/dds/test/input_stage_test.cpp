// The loop's input stage (input_stage.hpp) and the restart rule it uses (seq_restart.hpp),
// sample by sample through offer_*(): missions swapped in, paths flown or parked, threats in
// generation order and carried into the next mission, states validated and stamped, rejections
// counted with their reason. No domain: samples are built in memory.
// Flight commands, resent states, lockstep's others and unresolved writers: input_stage_command_test.cpp.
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

TEST_CASE("seq restart: kSamples stale states in a row, each above the one before, are a new stream", "[executive][input]") {
  SeqRestartDetector d;
  for (std::uint64_t s = 1; s < SeqRestartDetector::kSamples; ++s) REQUIRE_FALSE(d.stale(s));
  CHECK(d.run() == SeqRestartDetector::kSamples - 1);
  CHECK(d.stale(SeqRestartDetector::kSamples));
  // Not increasing: the run starts over.
  SeqRestartDetector e;
  for (std::uint64_t s = 1; s < SeqRestartDetector::kSamples; ++s) e.stale(s);
  CHECK_FALSE(e.stale(3));
  CHECK(e.run() == 1);
  // An accepted state breaks the run.
  for (std::uint64_t s = 4; s < 10; ++s) e.stale(s);
  e.accepted();
  CHECK(e.run() == 0);
  CHECK_FALSE(e.stale(11));
}


TEST_CASE("input stage: a mission is swapped in at a tick boundary and its path flown", "[executive][input]") {
  Stage s;
  s.in.swap_in_mission();
  CHECK(s.in.mission() == nullptr);
  s.post_mission(1);
  s.in.set_time(0, 0.0);
  s.in.swap_in_mission();
  REQUIRE(s.in.mission() != nullptr);
  CHECK(s.in.mission()->mission_id == 1);
  CHECK(s.in.mission_serial() == 1);
  CHECK(s.in.period_ns() == 100'000'000);
  s.path(1, 1, s.world.path);
  CHECK(s.in.flown_plan_id() == 1);
  CHECK(s.in.seen().plan_id == 1);
  CHECK(s.in.taken().paths == 1);
  CHECK(s.drain_events() == std::vector<LoopEvent::Kind>{LoopEvent::Kind::mission_started, LoopEvent::Kind::path_flown});
  // An old plan again changes nothing; a NaN key node is rejected with its field.
  s.path(1, 1, s.world.path);
  CHECK(s.in.counters().rejected_paths == 0);
  std::vector<Vec2> bad = s.world.path;
  bad[1].y = kNaN;
  s.path(1, 2, bad);
  CHECK(s.in.flown_plan_id() == 1);
  CHECK(s.in.counters().rejected_paths == 1);
  CHECK_THAT(std::string(s.in.last_error().view()), Catch::StartsWith("global_path(vehicle 1, mission 1, plan 2).key_nodes_m[1]: not finite"));
  CHECK(std::string(s.in.last_path_error().view()) == std::string(s.in.last_error().view()));
  // A second mission replaces the first; the first goes back to the supervisor's side.
  s.post_mission(2);
  s.in.swap_in_mission();
  CHECK(s.in.mission()->mission_id == 2);
  CHECK(s.in.mission_serial() == 2);
  CHECK(s.in.flown_plan_id() == 0);
  std::unique_ptr<Mission> back = s.channel.missions.collect();
  REQUIRE(back);
  CHECK(back->mission_id == 1);
}

TEST_CASE("input stage: a path that comes before its mission is parked and flown once the mission is in", "[executive][input]") {
  Stage s;
  s.path(1, 1, s.world.path);  // no mission yet
  CHECK(s.in.flown_plan_id() == 0);
  s.path(7, 1, s.world.path);  // another mission's is newer: it is the one kept
  s.path(1, 1, s.world.path);
  s.post_mission(1);
  s.in.swap_in_mission();
  CHECK(s.in.flown_plan_id() == 1);
  CHECK(s.in.seen().plan_id == 1);
  s.path(9, 1, s.world.path);  // another mission's, while one flies: parked, not flown
  CHECK(s.in.flown_plan_id() == 1);
  CHECK(s.in.counters().rejected_paths == 0);
}

TEST_CASE("input stage: states are validated, stamped on the tick grid or by arrival, restarts detected", "[executive][input]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  s.in.offer_state(s.state(1, 1'500'000'000), true);
  REQUIRE(s.in.has_state());
  CHECK(s.in.state_seq() == 1);
  CHECK(s.in.state_stamp_s() == 15 * 0.1);  // mission time: k * dt exactly
  // Bad ones are rejected and counted, the good one kept.
  hexnav_msg_VehicleState nan = s.state(2);
  nan.x_m = kNaN;
  s.in.offer_state(nan, true);
  CHECK(s.in.state_seq() == 1);
  CHECK(s.in.counters().rejected_states == 1);
  CHECK_THAT(std::string(s.in.last_state_error().view()), Catch::Contains(".x_m: not finite"));
  CHECK(s.in.seen().state_seq == 2);  // taken, though rejected: the lockstep sync counts it
  hexnav_msg_VehicleState other = s.state(50);
  other.vehicle_id = 2;
  s.in.offer_state(other, true);  // another vehicle's: one of the others, not this one's state
  s.in.offer_state(s.state(3), false);  // no data: ignored
  CHECK(s.in.counters().rejected_states == 1);
  CHECK(s.in.taken().states == 4);
  CHECK(s.in.state_seq() == 1);
  CHECK(s.in.others_known() == 1);
  s.in.offer_state(s.state(30), true);
  REQUIRE(s.in.state_seq() == 30);
  s.drain_events();
  // A restarted numbering: rejected until kSamples in a row, the last accepted.
  for (int i = 1; i <= SeqRestartDetector::kSamples; ++i) s.in.offer_state(s.state(static_cast<std::uint64_t>(i)), true);
  CHECK(s.in.state_seq() == static_cast<std::uint64_t>(SeqRestartDetector::kSamples));
  CHECK(s.in.counters().rejected_states == 1 + SeqRestartDetector::kSamples - 1);
  CHECK(s.drain_events() == std::vector<LoopEvent::Kind>{LoopEvent::Kind::seq_restarted});

  Stage rt(true);  // real time: stamped with the tick's clock
  rt.post_mission(1);
  rt.in.swap_in_mission();
  rt.in.set_time(5, 0.73);
  rt.in.offer_state(rt.state(1, 999'000'000'000), true);
  CHECK(rt.in.state_stamp_s() == 0.73);
}

TEST_CASE("input stage: the other vehicles' states are the core's others, validated, stamped like ours, dropped when gone or quiet", "[executive][input][fleet]") {
  Stage s;
  s.post_mission(1);
  s.in.swap_in_mission();
  s.in.set_time(20, 2.0);
  const auto other = [&](std::uint32_t id, std::uint64_t seq, double x, std::int64_t stamp_ns = 2'000'000'000) {
    hexnav_msg_VehicleState m = s.state(seq, stamp_ns);
    m.vehicle_id = id;
    m.x_m = x;
    return m;
  };
  s.in.offer_state(s.state(1, 2'000'000'000), true);
  s.in.offer_state(other(3, 1, 900.0), true);  // heard of first, listed second: id order
  s.in.offer_state(other(2, 1, 500.0), true);
  REQUIRE(s.in.others_known() == 2);
  auto o = s.in.others(2.0);
  REQUIRE(o.size() == 2);
  CHECK(o[0].id == 2);
  CHECK(o[0].state.position_m.x == 500.0);
  CHECK(o[0].stamp_s == 2.0);  // lockstep: the time of the step it is first used in
  CHECK(o[1].id == 3);
  CHECK(s.in.state().position_m.x != 500.0);  // our own state is ours
  // A newer state replaces the older; a stale or duplicate one changes nothing.
  s.in.offer_state(other(2, 2, 520.0), true);
  s.in.offer_state(other(2, 2, 999.0), true);
  CHECK(s.in.others(2.0)[0].state.position_m.x == 520.0);
  // A bad one is rejected by name (the same rule as our own state), the last good one kept.
  hexnav_msg_VehicleState bad = other(2, 3, kNaN);
  s.in.offer_state(bad, true);
  CHECK(s.in.counters().rejected_states == 1);
  CHECK_THAT(std::string(s.in.last_state_error().view()), Catch::StartsWith("vehicle_state(vehicle 2, seq 3).x_m: not finite"));
  CHECK(s.in.others(2.0)[0].state.position_m.x == 520.0);
  // A restarted numbering (its simulator or autopilot restarted): the newest is its state.
  s.in.offer_state(other(2, 1, 530.0), true);
  CHECK(s.in.others(2.0)[0].state.position_m.x == 530.0);
  // Quiet for longer than state_timeout_s (0.35 s): left out, not extrapolated for ever.
  CHECK(s.in.others(2.0).size() == 2);  // the restarted one first used at 2.0 too
  CHECK(s.in.others(2.0 + 0.3).size() == 2);
  CHECK(s.in.others(2.0 + 0.4).empty());
  CHECK(s.in.others_known() == 2);
  // Its instance disposed (it landed) or its writer gone: out of the sky.
  dds_sample_info_t gone{};
  gone.valid_data = false;
  gone.instance_state = DDS_IST_NOT_ALIVE_DISPOSED;
  s.in.offer_state(other(2, 0, 0.0), gone);
  REQUIRE(s.in.others_known() == 1);
  CHECK(s.in.others(2.0)[0].id == 3);
  gone.instance_state = DDS_IST_NOT_ALIVE_NO_WRITERS;
  s.in.offer_state(other(3, 0, 0.0), gone);
  CHECK(s.in.others_known() == 0);
  CHECK(s.in.others(2.0).empty());
  // 31 others at most (a fleet of 32); the 32nd is refused by name.
  for (std::uint32_t id = 10; id < 10 + 31; ++id) s.in.offer_state(other(id, 1, 100.0 + id), true);
  CHECK(s.in.others_known() == 31);
  s.in.offer_state(other(99, 1, 100.0), true);
  CHECK(s.in.others_known() == 31);
  CHECK_THAT(std::string(s.in.last_state_error().view()), Catch::Contains(".vehicle_id: more than 31 other vehicles"));

  Stage rt(true);  // real time: stamped by arrival on the executive's clock
  rt.post_mission(1);
  rt.in.swap_in_mission();
  rt.in.set_time(5, 0.73);
  hexnav_msg_VehicleState m = rt.state(1, 999'000'000'000);
  m.vehicle_id = 2;
  rt.in.offer_state(m, true);
  REQUIRE(rt.in.others(0.73).size() == 1);
  CHECK(rt.in.others(0.73)[0].stamp_s == 0.73);
}

TEST_CASE("input stage: threats in generation order, withdrawn on disposal, kept across missions, 64 at most", "[executive][input]") {
  Stage s;
  const Grid& g = s.world.scenario.map.grid();
  // Before a mission: the table still learns them.
  s.threat(1, g.center({9, 2}), 300.0, 5);
  s.threat(2, g.center({9, 4}), 300.0, 2);
  s.in.end_threats();
  REQUIRE(s.in.threats().size() == 2);
  CHECK(s.in.threats().known()[0].id == 2);  // generation 2 was written first
  CHECK(s.in.seen().threat_generation == 5);
  s.post_mission(1);
  s.in.swap_in_mission();
  const auto known = s.in.mission()->exec->known_popups();
  REQUIRE(known.size() == 2);
  CHECK(known[0].id == 2);
  CHECK(known[1].id == 1);
  CHECK(s.in.seen().threat_generation == 0);  // a new mission's numbering
  // A disposal withdraws, from the table and the executive.
  s.threat(2, {}, 0.0, 0, DDS_IST_NOT_ALIVE_DISPOSED);
  s.in.end_threats();
  CHECK(s.in.threats().size() == 1);
  CHECK(s.in.mission()->exec->known_popups().size() == 1);
  // A writer gone is not a threat gone.
  s.threat(1, {}, 0.0, 0, DDS_IST_NOT_ALIVE_NO_WRITERS);
  s.in.end_threats();
  CHECK(s.in.threats().size() == 1);
  // Bad reports are rejected with their field.
  s.threat(-4, g.center({1, 1}), 300.0, 6);
  s.in.end_threats();
  CHECK(s.in.counters().rejected_threats == 1);
  CHECK_THAT(std::string(s.in.last_threat_error().view()), Catch::StartsWith("threat_report(source 1, threat -4).threat_id: must be >= 0"));
  // A report without a source is rejected by name.
  s.threat(5, g.center({1, 1}), 300.0, 7, DDS_IST_ALIVE, 0);
  s.in.end_threats();
  CHECK(s.in.counters().rejected_threats == 2);
  CHECK_THAT(std::string(s.in.last_threat_error().view()), Catch::StartsWith("threat_report(source 0, threat 5).source_id: must be > 0"));
  // 64 known at once (16 sources of 4 besides source 1's); the 65th is kept pending, and the
  // vehicle holds until there is room.
  const auto source_of = [](int i) { return static_cast<std::uint32_t>(10 + i / 4); };
  for (int i = 0; i < kMaxThreats - 1; ++i)
    s.threat(100 + i, {static_cast<double>(i) * 50.0, -5000.0}, 10.0, 10 + static_cast<std::uint64_t>(i), DDS_IST_ALIVE, source_of(i));
  s.in.end_threats();
  CHECK(s.in.threats().size() == kMaxThreats);
  CHECK_FALSE(s.in.threats_unknown());
  s.threat(500, {0.0, -6000.0}, 10.0, 200, DDS_IST_ALIVE, 99);
  s.in.end_threats();
  CHECK(s.in.threats().size() == kMaxThreats);
  CHECK(s.in.threats_unknown());
  CHECK(s.in.counters().rejected_threats == 2);  // pending is not rejected
  CHECK_THAT(std::string(s.in.last_error().view()), Catch::Contains("more than 64 threats known at once: kept pending, the vehicle holds"));
  // One withdrawn: the pending one comes in, the hold ends.
  s.threat(100, {}, 0.0, 0, DDS_IST_NOT_ALIVE_DISPOSED, source_of(0));
  s.in.end_threats();
  CHECK(s.in.threats().size() == kMaxThreats);
  CHECK_FALSE(s.in.threats_unknown());
  CHECK(s.in.threats().known().back().source == 99);
  CHECK(s.in.taken().threats == 6 + kMaxThreats + 1);
}

TEST_CASE("input stage: decoys cannot starve the table: one source's flood is capped, implausible reports are rejected, the real pop-ups known",
          "[executive][input][threats][security]") {
  Stage s;
  const Grid& g = s.world.scenario.map.grid();
  s.post_mission(1);
  s.in.swap_in_mission();
  // vehicle-2's key floods 64 one-metre decoys as source 2, then a disk of 1e6 m and one far away.
  for (int i = 0; i < kMaxThreats; ++i) s.threat(i, {static_cast<double>(i) * 10.0, -9000.0}, 1.0, 1 + static_cast<std::uint64_t>(i), DDS_IST_ALIVE, 2);
  s.threat(900, g.center({5, 5}), 1e6, 100, DDS_IST_ALIVE, 2);
  s.threat(901, {5e7, 0.0}, 100.0, 101, DDS_IST_ALIVE, 2);
  s.in.end_threats();
  CHECK(s.in.threats().count_of(2) == ThreatLimits{}.per_source);
  CHECK(s.in.counters().rejected_threats == static_cast<std::uint64_t>(kMaxThreats - ThreatLimits{}.per_source + 2));
  CHECK_FALSE(s.in.threats_unknown());
  // The simulator's pop-ups (source 1) all come in; the executive knows them.
  for (int i = 0; i < 3; ++i) s.threat(i, g.center({9, 2 + 2 * i}), 300.0, 200 + static_cast<std::uint64_t>(i), DDS_IST_ALIVE, 1);
  s.in.end_threats();
  CHECK(s.in.threats().count_of(1) == 3);
  int real = 0;
  for (const auto& k : s.in.mission()->exec->known_popups()) real += k.radius_m == 300.0;
  CHECK(real == 3);
  // Each rejection says why, by field.
  hexnav_msg_ThreatReport big{};
  big.source_id = 2;
  big.threat_id = 900;
  big.radius_m = 1e6;
  dds_sample_info_t info{};
  info.valid_data = true;
  info.instance_state = DDS_IST_ALIVE;
  const ThreatResult r = check_threat(big, info, ThreatLimits{});
  CHECK(r.action == ThreatAction::rejected);
  CHECK(std::string(r.why.field) == "radius_m");
  // A tighter limit from the options.
  ThreatLimits tight;
  tight.max_radius_m = 200.0;
  s.in.set_threat_limits(tight);
  s.threat(7, g.center({9, 9}), 300.0, 300, DDS_IST_ALIVE, 1);
  s.in.end_threats();
  CHECK_THAT(std::string(s.in.last_threat_error().view()), Catch::Contains("radius_m: implausible: above --threat-max-radius"));
}

TEST_CASE("input stage: two sources' threats of one id are two pop-ups, a disposal withdraws its source's only", "[executive][input][threats]") {
  Stage s;
  const Grid& g = s.world.scenario.map.grid();
  s.post_mission(1);
  s.in.swap_in_mission();
  // Threat 0 of simulator 1 and threat 0 of a second source (another simulator, a sensor node).
  s.threat(0, g.center({9, 2}), 300.0, 1, DDS_IST_ALIVE, 1);
  s.threat(0, g.center({2, 9}), 200.0, 1, DDS_IST_ALIVE, 2);
  s.in.end_threats();
  REQUIRE(s.in.threats().size() == 2);
  auto known = s.in.mission()->exec->known_popups();
  REQUIRE(known.size() == 2);
  // One table, keyed by (source, id): the executive knows both by their own keys.
  CHECK(known[0].id == 0);
  CHECK(known[1].id == 0);
  CHECK(known[0].source == 1);
  CHECK(known[1].source == 2);
  CHECK(s.run.threats().find(2, 0) == &known[1]);
  CHECK(known[0].radius_m == 300.0);
  CHECK(known[1].radius_m == 200.0);
  // The replan request names each by its own key.
  std::vector<hexnav_msg_Disk> disks(kMaxThreats);
  hexnav_msg_ReplanRequest r{};
  r.avoid._buffer = disks.data();
  r.avoid._maximum = kMaxThreats;
  fill_replan_request(r, 1, 1, ReplanRequest{}, known, 100.0);
  REQUIRE(r.avoid._length == 2);
  CHECK(r.avoid._buffer[0].source_id == 1);
  CHECK(r.avoid._buffer[0].threat_id == 0);
  CHECK(r.avoid._buffer[1].source_id == 2);
  CHECK(r.avoid._buffer[1].threat_id == 0);
  // Source 1 disposes its threat 0: source 2's stays, in the table and the executive.
  s.threat(0, {}, 0.0, 0, DDS_IST_NOT_ALIVE_DISPOSED, 1);
  s.in.end_threats();
  REQUIRE(s.in.threats().size() == 1);
  CHECK(s.in.threats().known()[0].source == 2);
  known = s.in.mission()->exec->known_popups();
  REQUIRE(known.size() == 1);
  CHECK(known[0].radius_m == 200.0);
  CHECK(known[0].center_m == g.center({2, 9}));
  // A new mission is given the one left.
  s.post_mission(2);
  s.in.swap_in_mission();
  REQUIRE(s.in.mission()->exec->known_popups().size() == 1);
  CHECK(s.in.mission()->exec->known_popups()[0].radius_m == 200.0);
}

TEST_CASE("input stage: a rejected mission's reason becomes last_error, its count the channel's", "[executive][input]") {
  Stage s;
  auto note = std::make_unique<ErrorNote>();
  note->text.add("mission_request(vehicle 1, mission 2).start: [40, 2] is off the grid");
  s.channel.rejections.post(std::move(note));
  s.channel.rejected = 1;
  s.in.take_rejection_note();
  CHECK(std::string(s.in.last_error().view()) == "mission_request(vehicle 1, mission 2).start: [40, 2] is off the grid");
  CHECK(s.in.counters().rejected_missions == 1);
  CHECK(s.channel.rejections.collect() != nullptr);  // given back to be freed
}
