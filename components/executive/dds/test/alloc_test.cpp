// The executive's loop thread allocates nothing once warmed up, in real time and in lockstep:
// the service runs its own threads, a peer plays the simulator and the planner over DDS, and
// alloc_counter.hpp counts operator new and malloc on the loop thread alone (registered through
// ServiceOptions::on_loop_thread) while states, threat reports (and their disposal), paths, a
// replan request and status publications go through it. Cyclone's threads, the supervisor
// (which builds missions) and the publisher (Cyclone allocates to serialise large samples) do
// not count.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

#include <unistd.h>

#include "alloc_counter.hpp"
#include "hexnav/dds/security.hpp"
#include "service_fixtures.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::test;
using hexnav::test::ThreadWatch;


TEST_CASE("after warm-up the loop thread allocates nothing while states, threats and paths arrive", "[executive][dds][alloc]") {
  // (states: its own and two other vehicles' of a fleet; threats: from two sources, one id in both)
  {  // The watch sees another thread's allocations (else a zero below would prove nothing), and
     // tells those Cyclone makes from ours.
    ThreadWatch probe;
    probe.attribute_to_library_of(reinterpret_cast<const void*>(&dds_write));
    std::thread([&probe] {
      hexnav::test::watch_this_thread(probe);
      probe.counting = true;
      auto p = std::make_unique<int>(1);
      probe.counting = false;
    }).join();
    REQUIRE(probe.total() > 0);
    REQUIRE(probe.in_library.load() == 0);
    std::thread([&probe] {
      probe.counting = true;
      hexnav::test::watch_this_thread(probe);
      char* text = dds_string_dup("cyclone allocates this");
      probe.counting = false;
      dds_free(text);
    }).join();
    REQUIRE(probe.in_library.load() == 1);
    REQUIRE(probe.outside_library() > 0);  // the make_unique above
  }
  // Real time with the command writer's DDS deadline QoS (the default) and without it
  // (--no-deadline-qos); lockstep offers none either way.
  // Secured (DDS Security as executive-1, the peer as sim-1 and the mission planner): the
  // samples decrypted and checked against their writers' partitions (the tables filled by the
  // readers' listeners, off the loop), the command encrypted (RTPS protection) on the loop.
  struct Run {
    LoopKind loop;
    bool deadline_qos;
    dds_domainid_t id;
    bool secured = false;
  };
  for (const Run run : {Run{LoopKind::realtime, true, 35}, Run{LoopKind::realtime, false, 37}, Run{LoopKind::lockstep, true, 36},
                        Run{LoopKind::realtime, true, 38, true}, Run{LoopKind::lockstep, true, 39, true}}) {
    const LoopKind loop = run.loop;
    const dds_domainid_t id = run.id;
    INFO(to_string(loop) << (loop == LoopKind::realtime ? (run.deadline_qos ? ", command deadline QoS" : ", no deadline QoS") : "")
                         << (run.secured ? ", secured" : ""));
    PeerCredentials peer_cred;
    if (run.secured) {
      const TestCredentials& c = test_credentials();
      dds::use_credentials(c.executive);  // the service's participant
      peer_cred.sim = &c.executive;
      peer_cred.planner = &c.executive;
    }
    struct Plain {
      ~Plain() { dds::use_credentials(std::nullopt); }
    } plain_after;
    dds::Domain domain(id, dds::loopback_config_xml());
    ThreadWatch watch;
    watch.attribute_to_library_of(reinterpret_cast<const void*>(&dds_write));
    ServiceOptions o = test_options(id, loop);
    o.log = false;
    o.deadline_qos = run.deadline_qos;
    // The service's default status rate, not the tests' 20 Hz: every status is a sample the
    // publisher thread takes from Cyclone's pool of serialised samples, whose free list is
    // split into a few slots shared by the threads of the process. When the publisher shares
    // the loop's slot and drains it faster than the loop's takes refill it, the loop's next
    // command write finds it empty and Cyclone mallocs a pooled sample (seen under ctest -j3
    // at 20 Hz, in dds_write of the command; docs/executive.md#measured).
    o.status_hz = ServiceOptions{}.status_hz;
    o.speed = 5.0;  // real time: a tick every 20 ms of wall time
    o.on_loop_thread = [&watch] { hexnav::test::watch_this_thread(watch); };
    ExecutiveService service(o);
    service.start();
    Peer peer(id, 1, run.secured ? &peer_cred : nullptr);
    peer.wait_for_executive();
    OpenWorld w;
    const Grid& g = w.scenario.map.grid();
    const VehicleLimits limits = ExecutiveConfig{}.limits;
    // One tick: lockstep, the simulator's state, clock and the command answering them; real
    // time, the next command, answered with the vehicle's next state.
    std::unique_ptr<LockstepSim> sim;
    std::uint64_t seq = 0;
    std::uint64_t other_seq = 0;
    const auto run_tick = [&] {
      // Two other vehicles of a fleet, far off in the map's corners, stamped as ours are: in
      // lockstep in the clock (SimClock.sky), in real time as their own samples.
      const std::int64_t stamp = loop == LoopKind::lockstep && sim ? static_cast<std::int64_t>(sim->tick) * 100'000'000 : 0;
      ++other_seq;
      std::vector<hexnav_msg_SkyVehicle> sky;
      for (std::uint32_t v : {2U, 3U}) {
        VehicleState other;
        other.position_m = v == 2 ? g.center({0, 0}) : g.center({g.rows() - 1, g.cols() - 1});
        other.v_mps = 0.0;
        if (loop == LoopKind::lockstep) {
          sky.push_back(Peer::sky_vehicle(v, other_seq, stamp, other));
        } else {
          peer.send_other_state(v, other_seq, stamp, other);
        }
      }
      if (loop == LoopKind::lockstep) peer.set_sky(std::move(sky));
      if (loop == LoopKind::lockstep) {
        sim->step();
      } else {
        const auto cmd = peer.next_command();
        REQUIRE(cmd);
        sim->vehicle.step({cmd->v_mps, cmd->omega_radps}, 0.1);
        peer.send_state(++seq, 0, sim->vehicle.state());
      }
    };
    const auto fly = [&](std::uint64_t mission) {
      peer.send_mission(mission, w.scenario);
      peer.send_path(mission, 1, w.path);
      REQUIRE(peer.wait_status([&](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == mission && s.plan_id == 1; }));
      sim = std::make_unique<LockstepSim>(peer, mission, limits, w.start_state());
      if (loop == LoopKind::realtime) peer.send_state(++seq, 0, sim->vehicle.state());
    };

    // Warm-up, mission 1: Cyclone's per-thread state set up and its pool of serialised samples
    // at its working set. Samples allocated on one thread and freed on another move between
    // the threads' slots of the pool's free list in magazines, and the free list mallocs a
    // magazine while too few circulate: in lockstep (a tick takes well under a millisecond)
    // seen within the first few hundred ticks, none after 1500 (the service reads SimClock
    // rather than taking it so that the loop frees no more samples than it allocates:
    // service_endpoints.hpp).
    fly(1);
    const int warm_up = loop == LoopKind::lockstep ? 1500 : 20;
    for (int k = 0; k < warm_up; ++k) run_tick();
    // Mission 2 (swapped in by the loop at a tick boundary): every reader and writer used
    // once (threat report and disposal, a replan request, status).
    fly(2);
    for (int k = 0; k < 20; ++k) run_tick();
    peer.send_threat(1, g.center({9, 2}), 300.0);
    run_tick();
    peer.dispose_threat(1);
    run_tick();
    peer.send_threat(2, w.path[1], 500.0);  // on key node 1: replan request 1
    run_tick();
    REQUIRE(peer.wait_replan(1));
    peer.dispose_threat(2);
    const std::vector<Vec2> plan2{sim->vehicle.state().position_m, g.center({4, 4}), w.path[2]};
    peer.send_path(2, 2, plan2);
    for (int k = 0; k < 20; ++k) run_tick();
    REQUIRE(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 2 && s.plan_id == 2 && s.known_threats == 0; }));

    // Measured: new states every tick, threats appearing, moving and disposed, a replan
    // request and its answer, another unsolicited path.
    const std::uint64_t ticks_before = service.telemetry().ticks;
    const std::uint64_t statuses_before = service.telemetry().statuses;
    watch.counting = true;
    for (int k = 0; k < 200; ++k) {
      if (k % 25 == 5) peer.send_threat(10 + k / 25, g.center({10, 1 + k / 25}), 250.0);
      if (k % 25 == 15) peer.send_threat(10 + k / 25, g.center({10, 2 + k / 25}), 300.0);  // moved
      if (k == 120) peer.dispose_threat(10);
      if (k == 130) peer.send_threat(11, g.center({1, 1}), 200.0, 2);  // source 2's threat 11: another threat
      if (k == 170) peer.dispose_threat(11, 2);                        // gone; source 1's threat 11 stays
      if (k == 60) peer.send_threat(30, g.center({4, 4}), 400.0);  // covers plan 2's node 1: request 2
      if (k == 62) {
        REQUIRE(peer.wait_replan(2));
        const std::vector<Vec2> plan3{sim->vehicle.state().position_m, g.center({6, 2}), w.path[2]};
        peer.send_path(2, 3, plan3);
      }
      run_tick();
    }
    REQUIRE(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.plan_id == 3; }));
    watch.counting = false;
    const adapter::Telemetry t = service.telemetry();
    CHECK(t.plan_id == 3);
    CHECK(t.known_threats == 8);  // 30 and 11..17 (10 was disposed)
    CHECK(t.counters.rejected_states + t.counters.rejected_paths + t.counters.rejected_threats == 0);
    // At least the two the changes force (holding for request 2, following plan 3), besides
    // those at the status rate.
    CHECK(t.statuses - statuses_before >= 2);
    // The loop's telemetry follows its last command by a moment.
    CHECK(eventually([&] { return service.telemetry().ticks - ticks_before >= 200; }));
    const std::uint64_t measured = service.telemetry().ticks - ticks_before;
    INFO(watch.news.load() << " operator new, " << watch.mallocs.load() << " malloc on the loop thread over " << measured
                            << " ticks, " << watch.in_library.load() << " of them called from Cyclone");
    // Ours: none. Cyclone's: it refills its pools of serialised samples on whichever thread
    // finds its slot of the free list empty, which under load (threads preempted holding a slot,
    // so others move to another) is now and then the loop's. Bounded and rare, not one per write
    // or take: an allocation per tick (or the 2 per write of a large sample) fails this.
    CHECK(watch.outside_library() == 0);
    CHECK(watch.in_library.load() * 4 <= measured);
    std::fprintf(stderr, "alloc %s%s%s: %llu operator new, %llu malloc on the loop thread over %llu ticks, %llu of them called from Cyclone\n",
                 to_string(loop), loop == LoopKind::realtime ? (run.deadline_qos ? " (deadline QoS)" : " (no deadline QoS)") : "",
                 run.secured ? ", secured" : "", static_cast<unsigned long long>(watch.news.load()),
                 static_cast<unsigned long long>(watch.mallocs.load()), static_cast<unsigned long long>(measured),
                 static_cast<unsigned long long>(watch.in_library.load()));
    if (watch.total() != 0) watch.print_traces();
    service.stop();
    service.join();
  }
}
