// The executive's tick body allocates nothing once warmed up: taking states, threat reports
// (and their disposal) and paths into reserved buffers, stepping the Executive, writing the
// command, a replan request and the status (alloc_counter.hpp counts operator new and malloc
// on the calling thread; Cyclone's own threads do not count).
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "alloc_counter.hpp"
#include "peer.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::test;
using hexnav::test::count_allocations;

TEST_CASE("after warm-up the tick body allocates nothing while states, threats and paths arrive", "[executive][dds][alloc]") {
  for (LoopKind loop : {LoopKind::realtime, LoopKind::lockstep}) {
    const dds_domainid_t id = loop == LoopKind::realtime ? 35 : 36;
    INFO(to_string(loop));
    dds::Domain domain(id, dds::loopback_config_xml());
    ServiceOptions o = test_options(id, loop);
    o.log = false;
    ExecutiveService service(o);  // no threads: the test thread plays loop and supervisor
    Peer peer(id);
    peer.wait_for_executive();
    OpenWorld w;
    peer.send_mission(1, w.scenario);
    REQUIRE(eventually([&] { return service.poll_missions() == 1; }));
    peer.send_path(1, 1, w.path);
    ExecutiveConfig cfg;
    VehicleModel vehicle(cfg.limits, w.start_state());
    const Grid& g = w.scenario.map.grid();

    std::uint64_t seq = 0;
    std::uint64_t tick = 0;
    std::uint64_t total_news = 0, total_mallocs = 0, measured = 0;
    const auto run_tick = [&](bool count) {
      peer.send_state(++seq, static_cast<std::int64_t>(tick) * kPeriodNs, vehicle.state());
      std::this_thread::sleep_for(std::chrono::milliseconds(3));  // delivered before the tick
      const double now_s = static_cast<double>(tick) * 0.1;
      const auto n = count_allocations([&] { service.tick(tick, now_s, static_cast<std::int64_t>(tick) * kPeriodNs); });
      if (count) {
        if (n.total() != 0) WARN("tick " << tick << ": " << n.news << " new, " << n.mallocs << " malloc");
        total_news += n.news;
        total_mallocs += n.mallocs;
        ++measured;
      }
      service.publish_outbox();  // the publisher thread's part (status, replan request)
      const auto cmd = peer.wait_command(tick, DDS_SECS(5));
      REQUIRE(cmd);
      vehicle.step({cmd->v_mps, cmd->omega_radps}, 0.1);
      service.collect_returned();
      ++tick;
    };

    // Warm-up: every reader and writer used once (threat report and disposal, a replan
    // request, status), Cyclone's per-thread state set up.
    for (int k = 0; k < 20; ++k) run_tick(false);
    peer.send_threat(1, g.center({9, 2}), 300.0);
    run_tick(false);
    peer.dispose_threat(1);
    run_tick(false);
    peer.send_threat(2, w.path[1], 500.0);  // on key node 1: replan request 1
    run_tick(false);
    REQUIRE(peer.wait_replan(1));
    peer.dispose_threat(2);
    const std::vector<Vec2> plan2{vehicle.state().position_m, g.center({4, 4}), w.path[2]};
    peer.send_path(1, 2, plan2);
    for (int k = 0; k < 20; ++k) run_tick(false);
    REQUIRE(service.telemetry().plan_id == 2);

    // Measured: new states every tick, threats appearing, moving and disposed, a replan
    // request and its answer, another unsolicited path.
    for (int k = 0; k < 200; ++k) {
      if (k % 25 == 5) peer.send_threat(10 + k / 25, g.center({10, 1 + k / 25}), 250.0);
      if (k % 25 == 15) peer.send_threat(10 + k / 25, g.center({10, 2 + k / 25}), 300.0);  // moved
      if (k == 120) peer.dispose_threat(10);
      if (k == 60) peer.send_threat(30, g.center({4, 4}), 400.0);  // covers plan 2's node 1: request 2
      if (k == 62) {
        REQUIRE(peer.wait_replan(2));
        const std::vector<Vec2> plan3{vehicle.state().position_m, g.center({6, 2}), w.path[2]};
        peer.send_path(1, 3, plan3);
      }
      run_tick(true);
    }
    const adapter::Telemetry t = service.telemetry();
    CHECK(t.plan_id == 3);
    CHECK(t.counters.rejected_states + t.counters.rejected_paths + t.counters.rejected_threats == 0);
    CHECK(t.statuses > 5);
    CHECK(measured == 200);
    INFO(total_news << " operator new, " << total_mallocs << " malloc over " << measured << " ticks");
    CHECK(total_news + total_mallocs == 0);
  }
}
