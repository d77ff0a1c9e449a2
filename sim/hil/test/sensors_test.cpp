// The sensors role (sensors.hpp) and the clock's writer (sim_clock.hpp) against a peer, on DDS
// domains 146-148: the pop-ups as the recorder's schedule makes them appear, as ThreatReports
// with rising generations, disposed at the end; and what each SimClock sample says.
#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "hexnav/hil/sensors.hpp"
#include "hexnav/hil/sim_clock.hpp"
#include "library.hpp"
#include "unit_support.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::hil;
using hexnav::hil::test::eventually;
using hexnav::hil::test::Sides;

TEST_CASE("sensors: pop-ups written as the schedule makes them appear, deferred near the vehicle, all disposed at the end", "[hil][sensors][dds]") {
  Sides sides(146);
  Scenario s = hexnav::test::load("u-trap-20");
  const Vec2 far{1000.0, 1000.0};
  const Vec2 near{9000.0, 9000.0};
  s.popups = {{"early", far, 200.0, 1.0}, {"near-vehicle", near, 300.0, 1.0}, {"late", {3000.0, 1000.0}, 250.0, 5.0}};
  const auto config = *executive::ExecutiveConfig::from_overrides(s.uav, s.source);
  flight::FlightRecorder rec(s, config, 300.0, 10.0);
  Sensors sensors(sides.sim, 1);
  Reader<hexnav_msg_ThreatReport> threats(sides.peer.participant, sides.peer.threat, profile::threat_report());
  WaitSet ws(sides.peer.participant);
  ws.attach(threats.data_condition(), 1);
  std::map<int, hexnav_msg_ThreatReport> got;
  std::set<int> disposed;
  const auto take = [&] {
    threats.take_each([&](const hexnav_msg_ThreatReport& t, const dds_sample_info_t& info) {
      if (info.valid_data) got[t.threat_id] = t;
      if (info.instance_state != DDS_IST_ALIVE) disposed.insert(t.threat_id);
    });
  };
  REQUIRE(threats.wait_for_writers(1, DDS_SECS(10)));

  sensors.sense(rec, 0.5, near);  // none due yet
  CHECK(sensors.reports() == 0);
  CHECK(sensors.generation() == 0);
  sensors.sense(rec, 1.0, near);  // "early" appears, "near-vehicle" is deferred
  CHECK(sensors.reports() == 1);
  CHECK(sensors.generation() == 1);
  REQUIRE(eventually(ws, [&] {
    take();
    return got.size() == 1;
  }));
  REQUIRE(got.count(0) == 1);
  CHECK(std::string(got[0].name) == "early");
  CHECK(got[0].center_m.x_m == far.x);
  CHECK(got[0].center_m.y_m == far.y);
  CHECK(got[0].radius_m == 200.0);
  CHECK(got[0].stamp_ns == 1'000'000'000);
  CHECK(got[0].generation == 1);
  sensors.sense(rec, 5.0, far + Vec2{0.0, 5000.0});  // the vehicle has gone: both others appear
  CHECK(sensors.reports() == 3);
  CHECK(sensors.generation() == 3);
  REQUIRE(eventually(ws, [&] {
    take();
    return got.size() == 3;
  }));
  CHECK(got[1].generation == 2);  // scenario order
  CHECK(got[2].generation == 3);
  CHECK(got[1].stamp_ns == 5'000'000'000);
  // As hexnav fly's schedule: the deferred one recorded as deferred, appearing at 5 s.
  CHECK(rec.schedule().events()[1].deferred);
  CHECK(rec.schedule().events()[1].appeared_s == 5.0);
  CHECK_FALSE(rec.schedule().events()[0].deferred);

  sensors.dispose_all();
  REQUIRE(eventually(ws, [&] {
    take();
    return disposed.size() == 3;
  }));
  CHECK(disposed == std::set<int>{0, 1, 2});
}

TEST_CASE("sensors: two simulators on one domain report the same threat id without overwriting or disposing each other's", "[hil][sensors][dds]") {
  Sides sides(148);
  Scenario s = hexnav::test::load("u-trap-20");
  s.popups = {{"mine", {1000.0, 1000.0}, 200.0, 1.0}};
  Scenario other = s;
  other.popups = {{"theirs", {3000.0, 2000.0}, 350.0, 1.0}};
  const auto config = *executive::ExecutiveConfig::from_overrides(s.uav, s.source);
  flight::FlightRecorder rec1(s, config, 0.0, 10.0);
  flight::FlightRecorder rec2(other, config, 0.0, 10.0);
  // Two simulators: two participants, sources 1 and 2, each with its pop-up 0.
  SimTopics second(148);
  Sensors one(sides.sim, 1);
  Sensors two(second, 2);
  Reader<hexnav_msg_ThreatReport> threats(sides.peer.participant, sides.peer.threat, profile::threat_report());
  WaitSet ws(sides.peer.participant);
  ws.attach(threats.data_condition(), 1);
  REQUIRE(threats.wait_for_writers(2, DDS_SECS(10)));
  using Key = std::pair<std::uint32_t, std::int32_t>;
  std::map<Key, hexnav_msg_ThreatReport> alive;
  std::set<Key> disposed;
  const auto take = [&] {
    threats.take_each([&](const hexnav_msg_ThreatReport& t, const dds_sample_info_t& info) {
      const Key k{t.source_id, t.threat_id};
      if (info.instance_state == DDS_IST_ALIVE && info.valid_data) alive[k] = t;
      if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED) {
        disposed.insert(k);
        alive.erase(k);
      }
    });
  };
  one.sense(rec1, 1.0, {9000.0, 9000.0});
  two.sense(rec2, 1.0, {9000.0, 9000.0});
  REQUIRE(eventually(ws, [&] {
    take();
    return alive.size() == 2;
  }));
  CHECK(std::string(alive[Key{1, 0}].name) == "mine");
  CHECK(alive[Key{1, 0}].radius_m == 200.0);
  CHECK(std::string(alive[Key{2, 0}].name) == "theirs");
  CHECK(alive[Key{2, 0}].radius_m == 350.0);
  // The first simulator's mission ends: its threat is disposed, the other's stays alive.
  one.dispose_all();
  REQUIRE(eventually(ws, [&] {
    take();
    return disposed.size() == 1;
  }));
  CHECK(disposed == std::set<Key>{Key{1, 0}});
  REQUIRE(alive.size() == 1);
  CHECK(alive.count(Key{2, 0}) == 1);
  two.dispose_all();
  REQUIRE(eventually(ws, [&] {
    take();
    return disposed.size() == 2;
  }));
  CHECK(alive.empty());
}

TEST_CASE("clock writer: one SimClock per tick with what was written before it, then SIM_FINISHED", "[hil][clock][dds]") {
  Sides sides(147);
  SimOptions o;
  o.vehicle_id = 3;
  o.mission_id = 77;
  SimClockWriter lockstep(sides.sim, o, 0.1);
  SimOptions rt = o;
  rt.vehicle_id = 4;
  rt.mode = ClockMode::realtime;
  rt.speed = 20.0;
  SimClockWriter realtime(sides.sim, rt, 0.05);
  Reader<hexnav_msg_SimClock> clocks(sides.peer.participant, sides.peer.clock, profile::sim_clock());
  WaitSet ws(sides.peer.participant);
  ws.attach(clocks.data_condition(), 1);
  REQUIRE(clocks.wait_for_writers(2, DDS_SECS(10)));
  CHECK(lockstep.connected());
  std::vector<hexnav_msg_SimClock> got;
  const auto next = [&] {
    const std::size_t n = got.size();
    REQUIRE(eventually(ws, [&] {
      clocks.take_each([&](const hexnav_msg_SimClock& c, const dds_sample_info_t& info) {
        if (info.valid_data) got.push_back(c);
      });
      return got.size() > n;
    }));
    return got.back();
  };
  lockstep.running(0, 0.0, {1, 0, 1});
  hexnav_msg_SimClock c = next();
  CHECK(c.vehicle_id == 3);
  CHECK(c.tick == 0);
  CHECK(c.stamp_ns == 0);
  CHECK(c.period_ns == 100'000'000);
  CHECK(c.mode == hexnav_msg_CLOCK_MODE_LOCKSTEP);
  CHECK(c.speed == 0.0);
  CHECK(c.state == hexnav_msg_SIM_RUNNING);
  CHECK(c.mission_id == 77);
  CHECK(c.state_seq == 1);
  CHECK(c.threat_generation == 0);
  CHECK(c.plan_id == 1);
  lockstep.running(1, 0.1, {0, 2, 3});
  c = next();
  CHECK(c.tick == 1);
  CHECK(c.stamp_ns == 100'000'000);
  CHECK(c.state_seq == 0);
  CHECK(c.threat_generation == 2);
  CHECK(c.plan_id == 3);
  CHECK(lockstep.ticks() == 2);
  lockstep.finished({0, 2, 3});
  c = next();
  CHECK(c.state == hexnav_msg_SIM_FINISHED);
  CHECK(c.tick == 2);
  CHECK(c.stamp_ns == 200'000'000);
  CHECK(lockstep.ticks() == 2);

  realtime.running(0, 0.0, {1, 0, 1});
  c = next();
  CHECK(c.vehicle_id == 4);
  CHECK(c.mode == hexnav_msg_CLOCK_MODE_REALTIME);
  CHECK(c.speed == 20.0);
  CHECK(c.period_ns == 50'000'000);
}
