// hexnav-executive's service over DDS in real time (and the status' planner liveliness): a test
// participant (peer.hpp) plays the simulator and the planner on the service's own in-process
// domain (ids 28, 29), answering each command with the vehicle's next state.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "service_fixtures.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::test;
using namespace std::chrono_literals;

TEST_CASE("real time: the loop ticks on its own clock, flies the states it gets and reports its cycle statistics",
          "[executive][dds][realtime]") {
  Flying f(28, LoopKind::realtime);
  // The vehicle answers every command with its next state, stamped by arrival.
  VehicleModel vehicle(mission_config().limits, f.world.start_state());
  std::vector<hexnav_msg_VelocityCommand> cmds;
  f.peer.drain_commands();
  std::uint64_t seq = 0;
  f.peer.send_state(++seq, 0, vehicle.state());
  while (cmds.size() < 15) {
    const auto c = f.peer.next_command();
    REQUIRE(c);
    cmds.push_back(*c);
    vehicle.step({c->v_mps, c->omega_radps}, 0.1);
    f.peer.send_state(++seq, 0, vehicle.state());
  }
  for (std::size_t i = 1; i < cmds.size(); ++i) {
    CHECK(cmds[i].tick > cmds[i - 1].tick);
    CHECK(cmds[i].stamp_ns > cmds[i - 1].stamp_ns);
    CHECK(cmds[i].seq > cmds[i - 1].seq);
  }
  int flying = 0;
  for (const auto& c : cmds) flying += c.mode == hexnav_msg_MODE_FOLLOWING && c.state_seq > 0;
  CHECK(flying >= 10);
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.cycle.cycles >= 10; });
  CHECK(st.loop == hexnav_msg_LOOP_REALTIME);
  CHECK_FALSE(st.realtime_sched);  // not asked for in tests
  CHECK_FALSE(st.memory_locked);
  CHECK(st.cycle.p50_us > 0.0F);
  CHECK(st.cycle.p99_us >= st.cycle.p50_us);
  CHECK(st.cycle.jitter_max_us > 0.0F);  // measured (its size is the machine's: benchmarks)
  f.service.stop();
  f.service.join();
  const adapter::Telemetry t = f.service.telemetry();
  const auto stats = f.service.run_stats();
  CHECK(stats.cycles == t.ticks);
  CHECK(stats.cycles >= cmds.size());
  CHECK(stats.overruns == t.overruns);
  CHECK(stats.skipped_releases >= stats.overruns);  // every overrun skips at least one release
  CHECK(stats.jitter_p50_us > 0.0);
  CHECK(stats.work_p50_us > 0.0);
  CHECK(stats.work_p99_us <= stats.work_max_us);
  const std::string text = f.service.stats_text();
  CHECK_THAT(text, Catch::StartsWith(std::to_string(stats.cycles) + " cycles (realtime)") && Catch::Contains("jitter us p50"));
  const std::string json = f.service.stats_json();
  for (const char* k : {"\"cycles\"", "\"overruns\"", "\"work_us\"", "\"jitter_us\"", "\"p99\"", "\"realtime_sched\"",
                        "\"memory_locked\"", "\"rejected\"", "\"jitter_measured\": true"}) {
    CHECK_THAT(json, Catch::Contains(k));
  }
}

TEST_CASE("ExecutiveStatus says whether a planner is alive (its status writer's liveliness)", "[executive][dds][status]") {
  dds::Domain domain(29, dds::loopback_config_xml());
  ExecutiveService service(test_options(29));
  service.start();
  Peer peer(29);
  REQUIRE(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mode == hexnav_msg_MODE_IDLE && !s.planner_alive; }));
  {
    dds::Topic<hexnav_msg_PlannerStatus> t(peer.participant(), dds::profile::planner_status());
    dds::Writer<hexnav_msg_PlannerStatus> w(peer.participant(), t, dds::profile::planner_status());
    hexnav_msg_PlannerStatus ps{};
    ps.planner_id = 1;
    ps.state = hexnav_msg_PLANNER_IDLE;
    REQUIRE(w.write(ps) == DDS_RETCODE_OK);
    const auto alive = peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.planner_alive; });
    REQUIRE(alive);
    CHECK(alive->mission_id == 0);  // no mission yet: idle, no commands
    CHECK(alive->mode == hexnav_msg_MODE_IDLE);
  }
  // The planner's writer is gone.
  CHECK(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return !s.planner_alive; }, 5000ms));
  CHECK(peer.drain_commands() == 0);
}

// Feeds a separately started `hexnav-executive --realtime --domain N` (HEXNAV_EXECUTIVE_DOMAIN=N)
// with the open-12 mission for HEXNAV_RT_SECONDS (10) s, answering every command with the
// vehicle's next state: its --stats-json then has the loop's jitter under load (hidden: run it
// by its tag).
TEST_CASE("feed a running real-time hexnav-executive (HEXNAV_EXECUTIVE_DOMAIN)", "[.][external-rt]") {
  const char* d = std::getenv("HEXNAV_EXECUTIVE_DOMAIN");
  if (d == nullptr) {
    WARN("HEXNAV_EXECUTIVE_DOMAIN is not set: nothing to feed");
    return;
  }
  const char* secs = std::getenv("HEXNAV_RT_SECONDS");
  const double run_s = secs != nullptr ? std::atof(secs) : 10.0;
  Peer peer(static_cast<dds_domainid_t>(std::atoi(d)));
  peer.wait_for_executive();
  OpenWorld w;
  const auto mission = static_cast<std::uint64_t>(std::time(nullptr));
  peer.send_mission(mission, w.scenario);
  peer.send_path(mission, 1, w.path);
  REQUIRE(peer.wait_status([&](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == mission && s.plan_id == 1; }));
  VehicleModel vehicle(mission_config().limits, w.start_state());
  std::uint64_t seq = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t slow = 0;  // commands whose tick took more than 1 ms until the write
  peer.send_state(++seq, 0, vehicle.state());
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(run_s)) {
    const auto c = peer.next_command();
    REQUIRE(c);
    if (c->cycle_us > 1000.0F) {
      ++slow;
      WARN("tick " << c->tick << ": " << c->cycle_us << " us until the command (mode " << c->mode << ")");
    }
    vehicle.step({c->v_mps, c->omega_radps}, 0.1);
    peer.send_state(++seq, 0, vehicle.state());
  }
  const auto st = peer.wait_status([](const hexnav_msg_ExecutiveStatus&) { return true; });
  REQUIRE(st);
  WARN("fed " << seq << " states, " << slow << " slow commands; status: mode " << st->mode << ", cycles " << st->cycle.cycles
              << ", overruns " << st->cycle.overruns << ", work p50/p99 " << st->cycle.p50_us << "/" << st->cycle.p99_us
              << " us, jitter p99 " << st->cycle.jitter_p99_us << " max " << st->cycle.jitter_max_us << " us");
}
