// The supervisor (supervisor.hpp) and the loop's events (loop_events.hpp): missions built from
// MissionRequest samples and posted, rejections counted and handed to the loop, log lines from
// the event ring and the telemetry, rate limited. No domain: samples are built in memory and
// the log goes to a capturing spdlog sink.
#include <catch2/catch.hpp>

#include <mutex>
#include <spdlog/sinks/base_sink.h>
#include <string>
#include <vector>

#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/adapter/supervisor.hpp"
#include "peer.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::adapter;

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

struct Captured : spdlog::sinks::base_sink<std::mutex> {
  std::vector<std::pair<spdlog::level::level_enum, std::string>> lines;
  void sink_it_(const spdlog::details::log_msg& m) override { lines.emplace_back(m.level, std::string(m.payload.data(), m.payload.size())); }
  void flush_() override {}
};

struct Rig {
  std::shared_ptr<Captured> sink = std::make_shared<Captured>();
  MissionChannel channel;
  EventRing events;
  Supervisor sup{1, channel, events, std::make_shared<spdlog::logger>("test", sink)};
  const std::vector<std::pair<spdlog::level::level_enum, std::string>>& lines() const { return sink->lines; }
};

struct Request {
  dds::Sample<hexnav_msg_MissionRequest> r;
  Request(std::uint64_t mission_id, const Scenario& s, std::uint32_t vehicle = 1) {
    r->vehicle_id = vehicle;
    r->mission_id = mission_id;
    r->seed = 1;
    REQUIRE_FALSE(dds::set_scenario_fields(*r, s));
  }
};

// The loop's side of the mailbox: take what was posted, give back the previous one.
std::unique_ptr<Mission> take(MissionChannel& ch, std::unique_ptr<Mission> current = nullptr) {
  Mission* fresh = ch.missions.take();
  if (fresh != nullptr) ch.missions.give_back(current.release());
  return std::unique_ptr<Mission>(fresh);
}

}  // namespace

TEST_CASE("build_mission: the scenario, its uav overrides, popup_capacity 64, the limits and the period", "[executive][supervisor]") {
  test::OpenWorld w;
  w.scenario.uav.push_back({"v_max_mps", 30.0, 0});
  Request req(5, w.scenario);
  Result<std::unique_ptr<Mission>> m = build_mission(*req.r);
  REQUIRE(m.ok());
  const Mission& mission = **m;
  CHECK(mission.mission_id == 5);
  CHECK(mission.name == "open-12");
  CHECK(mission.config.popup_capacity == kMaxThreats);
  CHECK(mission.config.limits.v_max_mps == 30.0);
  CHECK(mission.limits.v_max_mps == 30.0);
  CHECK(mission.limits.area_max_m.x > 0.0);
  CHECK(mission.period_ns == 100'000'000);
  CHECK(mission.key_nodes.size() == static_cast<std::size_t>(mission.config.max_key_nodes));
  REQUIRE(mission.exec != nullptr);
  CHECK(mission.exec->last().mode == Mode::idle);

  Scenario off = w.scenario;
  off.start = {40, 2};
  Request bad(6, off);
  const auto e = build_mission(*bad.r);
  REQUIRE_FALSE(e.ok());
  CHECK_THAT(e.error().to_string(), Catch::StartsWith("mission_request(vehicle 1, mission 6).start"));
}

TEST_CASE("supervisor: accepted missions are posted and logged, repeats and other vehicles ignored", "[executive][supervisor]") {
  Rig rig;
  test::OpenWorld w;
  Request one(1, w.scenario);
  CHECK(rig.sup.offer(*one.r, true));
  REQUIRE(rig.lines().size() == 1);
  CHECK(rig.lines()[0].first == spdlog::level::info);
  CHECK(rig.lines()[0].second == "mission 1 accepted (open-12: 12x12 hex, 1000 m, 0 uav overrides, control period 0.1 s)");
  CHECK_FALSE(rig.sup.offer(*one.r, true));   // the same mission again
  CHECK_FALSE(rig.sup.offer(*one.r, false));  // a disposal
  Request other(9, w.scenario, 2);
  CHECK_FALSE(rig.sup.offer(*other.r, true));
  CHECK(rig.lines().size() == 1);
  // A second mission before the loop took the first replaces it.
  Request two(2, w.scenario);
  CHECK(rig.sup.offer(*two.r, true));
  CHECK_THAT(rig.lines().back().second, Catch::EndsWith("; mission 1 replaced before it flew"));
  std::unique_ptr<Mission> flying = take(rig.channel);
  REQUIRE(flying);
  CHECK(flying->mission_id == 2);
  // The loop gives the old one back when a third comes; collect() frees it.
  Request three(3, w.scenario);
  CHECK(rig.sup.offer(*three.r, true));
  flying = take(rig.channel, std::move(flying));
  CHECK(flying->mission_id == 3);
  CHECK(rig.channel.missions.collect() != nullptr);  // what collect() would free
  CHECK(rig.channel.rejected == 0);
}

TEST_CASE("supervisor: a rejected mission is counted, its reason handed to the loop and logged", "[executive][supervisor]") {
  Rig rig;
  test::OpenWorld w;
  Scenario bad_uav = w.scenario;
  bad_uav.uav.push_back({"warp_factor", 9.0, 0});
  Request req(4, bad_uav);
  CHECK_FALSE(rig.sup.offer(*req.r, true));
  CHECK(rig.channel.rejected == 1);
  CHECK_FALSE(rig.channel.missions.pending());
  ErrorNote* note = rig.channel.rejections.take();
  REQUIRE(note != nullptr);
  CHECK_THAT(std::string(note->text.view()), Catch::Contains("unknown uav parameter 'warp_factor'"));
  rig.channel.rejections.give_back(note);
  rig.sup.collect();
  CHECK(rig.channel.rejections.collect() == nullptr);  // collect() freed it
  REQUIRE(rig.lines().size() == 1);
  CHECK(rig.lines()[0].first == spdlog::level::warn);
  CHECK_THAT(rig.lines()[0].second, Catch::StartsWith("mission 4 rejected, the current mission continues: ") &&
                                        Catch::Contains("warp_factor"));
}

TEST_CASE("loop events: their log text", "[executive][supervisor]") {
  LoopEvent e;
  e.kind = LoopEvent::Kind::mode_changed;
  e.t_s = 3.94;
  e.tick = 38;
  e.from_mode = Mode::following;
  e.mode = Mode::holding;
  e.reason = Reason::state_stale;
  CHECK(describe(e) == "t=3.9 s tick 38: mode following -> holding/state_stale");
  CHECK_FALSE(is_warning(e));
  e.text.add("brake_blind");  // the transition the step took, as the service fills it
  CHECK(describe(e) == "t=3.9 s tick 38: mode following -> holding/state_stale (brake_blind)");
  e.text.clear();
  e.kind = LoopEvent::Kind::seq_restarted;
  e.a = 30;
  e.b = 10;
  CHECK(describe(e) == "t=3.9 s tick 38: vehicle state numbering restarted: seq 10 accepted after 10 increasing states below the last accepted 30");
  CHECK(is_warning(e));
  e.kind = LoopEvent::Kind::sync_timeout;
  e.text.add("vehicle state seq 4 (seen 3) ");
  CHECK(describe(e) == "t=3.9 s tick 38: lockstep sync timed out, stepping without vehicle state seq 4 (seen 3) ");
  LoopEvent p;
  p.kind = LoopEvent::Kind::path_flown;
  p.a = 2;
  p.b = 24;
  CHECK(describe(p) == "flying plan 2 (24 key nodes)");
  p.kind = LoopEvent::Kind::mission_started;
  p.a = 7;
  CHECK(describe(p) == "mission 7 swapped in at a tick boundary");
}

TEST_CASE("event ring: full at its capacity, what does not fit is dropped and counted", "[executive][supervisor]") {
  auto ring = std::make_unique<EventRing>();
  LoopEvent e;
  for (std::size_t i = 0; i < EventRing::kCapacity; ++i) {
    e.a = i;
    REQUIRE(ring->emit(e));
  }
  CHECK_FALSE(ring->emit(e));
  CHECK(ring->dropped() == 1);
  LoopEvent out;
  REQUIRE(ring->pop(out));
  CHECK(out.a == 0);
  CHECK(ring->emit(e));
}

TEST_CASE("supervisor log: events and counter deltas, at most 20 lines a second, rejections once a second per kind",
          "[executive][supervisor]") {
  Rig rig;
  Telemetry t;
  const std::int64_t t0 = 100 * kSecond;
  LoopEvent e;
  e.kind = LoopEvent::Kind::path_flown;
  for (int i = 0; i < 30; ++i) {
    e.a = static_cast<std::uint64_t>(i);
    rig.events.emit(e);
  }
  rig.sup.log(t, t0);
  CHECK(rig.lines().size() == static_cast<std::size_t>(Supervisor::kLinesPerSecond));
  CHECK(rig.lines().back().second == "flying plan 19 (0 key nodes)");
  // A second later: the suppressed lines are counted first.
  rig.sup.log(t, t0 + kSecond);
  REQUIRE(rig.lines().size() == 21);
  CHECK(rig.lines().back().second == "10 log lines suppressed (rate limit)");

  t.counters.rejected_states = 3;
  t.last_state_error.add("vehicle_state(vehicle 1, seq 7).x_m: not finite (got nan)");
  rig.sup.log(t, t0 + 2 * kSecond);
  REQUIRE(rig.lines().size() == 22);
  CHECK(rig.lines().back().first == spdlog::level::warn);
  CHECK(rig.lines().back().second == "3 vehicle states rejected (3 in all); last: vehicle_state(vehicle 1, seq 7).x_m: not finite (got nan)");
  t.counters.rejected_states = 5;
  rig.sup.log(t, t0 + 2 * kSecond + kSecond / 2);  // within the second: not yet
  CHECK(rig.lines().size() == 22);
  rig.sup.log(t, t0 + 3 * kSecond + kSecond / 2);
  REQUIRE(rig.lines().size() == 23);
  CHECK_THAT(rig.lines().back().second, Catch::StartsWith("2 vehicle states rejected (5 in all)"));

  t.overruns = 2;
  t.skipped_releases = 3;
  t.write_errors = 1;
  t.events_dropped = 4;
  rig.sup.log(t, t0 + 5 * kSecond);
  REQUIRE(rig.lines().size() == 26);
  CHECK(rig.lines()[23].second == "2 overruns (2 in all, 3 releases skipped)");
  CHECK(rig.lines()[24].second == "1 DDS writes failed (1 in all)");
  CHECK(rig.lines()[25].second == "4 loop events dropped (log ring full)");
  rig.sup.log(t, t0 + 6 * kSecond);  // nothing new
  CHECK(rig.lines().size() == 26);
}

TEST_CASE("supervisor without a logger: missions still flow, nothing is printed", "[executive][supervisor]") {
  MissionChannel channel;
  EventRing events;
  Supervisor sup(1, channel, events, nullptr);
  test::OpenWorld w;
  Request one(1, w.scenario);
  CHECK(sup.offer(*one.r, true));
  CHECK(channel.missions.pending());
  Telemetry t;
  t.overruns = 1;
  sup.log(t, 0);  // no logger: no effect, no crash
}
