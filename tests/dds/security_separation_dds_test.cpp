// DDS Security separates vehicles (docs/security.md): a vehicle's or an executive's key cannot
// command, state, threat-report or answer for another vehicle, at the topic level and in the real
// executive of a secured fleet.
#include "security_test_support.hpp"

#include <catch2/catch.hpp>

using namespace hexnav::test;
using namespace hexnav::security_test;
namespace dds = hexnav::dds;

namespace {

int run_separated_executive(int domain, const dds::Credentials& cred, const fs::path& stop) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_VelocityCommand> command(p, dds::profile::velocity_command());
    dds::Topic<hexnav_msg_VehicleState> state(p, dds::profile::vehicle_state());
    dds::Topic<hexnav_msg_ThreatReport> threat(p, dds::profile::threat_report());
    bool ok = refused("executive-1 writing velocity_command in v2", [&] {
      dds::Writer<hexnav_msg_VelocityCommand> w(p, command, dds::profile::velocity_command(), "v2");
    });
    dds::Writer<hexnav_msg_VelocityCommand> forged(p, command, dds::profile::velocity_command(), "v1");
    dds::Topic<hexnav_msg_ReplanRequest> replan(p, dds::profile::replan_request());
    ok &= refused("executive-1 writing replan_request in v2", [&] {
      dds::Writer<hexnav_msg_ReplanRequest> w(p, replan, dds::profile::replan_request(), "v2");
    });
    // A replan request for vehicle 2 from executive-1's writer in v1 (durable: the planner takes
    // it when it comes, and must reject it).
    dds::Writer<hexnav_msg_ReplanRequest> forged_replan(p, replan, dds::profile::replan_request(), "v1");
    {
      hexnav_msg_ReplanRequest rq{};
      rq.vehicle_id = 2;
      rq.mission_id = 1;
      rq.request_id = 77;
      forged_replan.write(rq);
    }
    // Its status: refused in v2; in v1, keyed vehicle 1 (genuine) and vehicle 2 (forged), durable.
    dds::Topic<hexnav_msg_ExecutiveStatus> status(p, dds::profile::executive_status());
    ok &= refused("executive-1 writing executive_status in v2", [&] {
      dds::Writer<hexnav_msg_ExecutiveStatus> w(p, status, dds::profile::executive_status(), "v2");
    });
    dds::Writer<hexnav_msg_ExecutiveStatus> statuses(p, status, dds::profile::executive_status(), "v1");
    for (std::uint32_t id : {1u, 2u}) {
      hexnav_msg_ExecutiveStatus es{};
      es.vehicle_id = id;
      es.mission_id = 5;
      es.mode = hexnav_msg_MODE_ARRIVED;
      statuses.write(es);
    }
    dds::WriterPartitions state_writers, threat_writers;
    dds::Reader<hexnav_msg_VehicleState> states(p, state, dds::profile::vehicle_state(), "*", state_writers);
    dds::Reader<hexnav_msg_ThreatReport> threats(p, threat, dds::profile::threat_report(), "*", threat_writers);
    unsigned long long states_ok = 0, states_forged = 0, threats_ok = 0, threats_forged = 0, wrong = 0;
    hexnav_msg_VelocityCommand c{};
    c.vehicle_id = 2;
    c.omega_radps = 0.4;  // the circle of issue 21
    const auto judged = [&] { return states_ok > 0 && states_forged > 0 && threats_ok > 0 && threats_forged > 0; };
    const auto give_up = std::chrono::steady_clock::now() + 120s;
    // until it has judged both kinds of each and the test says the simulator is done with its commands
    while (!(judged() && stopped(stop)) && std::chrono::steady_clock::now() < give_up) {
      ++c.seq;
      forged.write(c);
      states.take_each([&](const hexnav_msg_VehicleState& m, const dds_sample_info_t& i) {
        if (!i.valid_data) return;
        const bool in = state_writers.writer_in(i, dds::WriterPartitions::Prefix::vehicle, m.vehicle_id);
        if (m.vehicle_id == 1) (in ? states_ok : wrong) += 1;
        if (m.vehicle_id == 2) (in ? wrong : states_forged) += 1;
      });
      threats.take_each([&](const hexnav_msg_ThreatReport& m, const dds_sample_info_t& i) {
        if (!i.valid_data) return;
        const bool in = threat_writers.writer_in(i, dds::WriterPartitions::Prefix::source, m.source_id);
        if (m.source_id == 1) (in ? threats_ok : wrong) += 1;
        if (m.source_id == 2) (in ? wrong : threats_forged) += 1;
      });
      std::this_thread::sleep_for(20ms);
    }
    std::fprintf(stderr, "executive-1: states of vehicle 1 taken %llu, of vehicle 2 rejected %llu; threats of source 1 taken %llu, of source 2 rejected %llu; "
                 "misjudged %llu; writers looked up %llu + %llu\n",
                 states_ok, states_forged, threats_ok, threats_forged, wrong, state_writers.lookups(), threat_writers.lookups());
    ok &= judged() && wrong == 0;
    // one look-up per writer (vehicle-1's one state writer, one threat writer), not per sample,
    // made by the readers' listeners as the writers matched
    ok &= state_writers.lookups() == 1 && threat_writers.lookups() == 1 && state_writers.failures() == 0;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "executive-1: %s\n", e.what());
    return 3;
  }
}

// vehicle-1: may not write in vehicle 2's partition or source 2's; its writers in v1 and src1
// write states of vehicles 1 and 2 and threats of sources 1 and 2 until `stop`.
int run_separated_vehicle(int domain, const dds::Credentials& cred, const fs::path& stop) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_VehicleState> state(p, dds::profile::vehicle_state());
    dds::Topic<hexnav_msg_ThreatReport> threat(p, dds::profile::threat_report());
    bool ok = refused("vehicle-1 writing vehicle_state in v2", [&] {
      dds::Writer<hexnav_msg_VehicleState> w(p, state, dds::profile::vehicle_state(), "v2");
    });
    ok &= refused("vehicle-1 writing threat_report in src2", [&] {
      dds::Writer<hexnav_msg_ThreatReport> w(p, threat, dds::profile::threat_report(), "src2");
    });
    dds::Writer<hexnav_msg_VehicleState> states(p, state, dds::profile::vehicle_state(), "v1");
    dds::Writer<hexnav_msg_ThreatReport> threats(p, threat, dds::profile::threat_report(), "src1");
    hexnav_msg_VehicleState st{};
    hexnav_msg_ThreatReport tr{};
    tr.radius_m = 1.0;  // the decoy of issue 21
    const auto give_up = std::chrono::steady_clock::now() + 120s;
    while (!stopped(stop) && std::chrono::steady_clock::now() < give_up) {
      ++st.seq;
      ++tr.generation;
      for (std::uint32_t id : {1u, 2u}) {
        st.vehicle_id = id;
        states.write(st);
        tr.source_id = id;
        threats.write(tr);
      }
      std::this_thread::sleep_for(20ms);
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vehicle-1: %s\n", e.what());
    return 3;
  }
}

// sim-1 as the simulator flying vehicles 1 and 2: a command reader per vehicle, each in its
// vehicle's partition. executive-1's commands (vehicle_id 2, written in v1) reach vehicle 1's
// reader only: vehicle 2's never matches that writer and takes nothing. 0 when so, within 60 s.
int run_separated_sim(int domain, const dds::Credentials& cred) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_VelocityCommand> command(p, dds::profile::velocity_command());
    dds::Reader<hexnav_msg_VelocityCommand> v1(p, command, dds::profile::velocity_command(), "v1");
    dds::Reader<hexnav_msg_VelocityCommand> v2(p, command, dds::profile::velocity_command(), "v2");
    // The ground station's executive_status readers: vehicle 2's in v2 (as GroundStation's) never
    // matches executive-1's writer (v1); one in every partition takes executive-1's statuses and
    // the writer check passes vehicle 1's, rejects the one keyed vehicle 2.
    dds::Topic<hexnav_msg_ExecutiveStatus> status(p, dds::profile::executive_status());
    dds::WriterPartitions v2_writers, any_writers;
    dds::Reader<hexnav_msg_ExecutiveStatus> status_v2(p, status, dds::profile::executive_status(), "v2", v2_writers);
    dds::Reader<hexnav_msg_ExecutiveStatus> status_any(p, status, dds::profile::executive_status(), "*", any_writers);
    unsigned long long status_ok = 0, status_forged = 0, status_wrong = 0;
    const auto give_up = std::chrono::steady_clock::now() + 60s;
    while ((v1.counts().valid < 5 || status_ok == 0 || status_forged == 0) && std::chrono::steady_clock::now() < give_up) {
      v1.take_latest();
      status_any.take_each([&](const hexnav_msg_ExecutiveStatus& m, const dds_sample_info_t& i) {
        if (!i.valid_data) return;
        const bool in = any_writers.writer_in(i, dds::WriterPartitions::Prefix::vehicle, m.vehicle_id);
        if (m.vehicle_id == 1) (in ? status_ok : status_wrong) += 1;
        if (m.vehicle_id == 2) (in ? status_wrong : status_forged) += 1;
      });
      std::this_thread::sleep_for(20ms);
    }
    v2.take_latest();
    status_v2.take_latest();
    std::fprintf(stderr, "sim-1: vehicle 1's reader took %llu commands (matched %d), vehicle 2's took %llu (matched %d); "
                 "executive_status in v2 took %llu (matched %d), in any: vehicle 1's %llu taken, vehicle 2's %llu rejected, misjudged %llu\n",
                 v1.counts().valid, v1.matched(), v2.counts().valid, v2.matched(), status_v2.counts().valid, status_v2.matched(),
                 status_ok, status_forged, status_wrong);
    return v1.counts().valid >= 5 && v2.counts().valid == 0 && v2.matched() == 0 && status_v2.counts().valid == 0 &&
                   status_v2.matched() == 0 && status_ok > 0 && status_forged > 0 && status_wrong == 0
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim-1: %s\n", e.what());
    return 3;
  }
}

// The observer as hexnav-bridge runs it: a TopicTap on executive_status (every partition, each
// sample's writer checked): executive-1's status of vehicle 1 is delivered, its status keyed
// vehicle 2 (written in v1) dropped and counted. 0 when so, within 60 s.
int run_separated_tap(int domain, const dds::Credentials& cred) {
  try {
    dds::Participant p(domain, &cred);
    hexnav::bridge::TopicTap tap(p, {"hexnav/executive_status"});
    unsigned long long v1 = 0, v2 = 0;
    const auto give_up = std::chrono::steady_clock::now() + 60s;
    while ((v1 == 0 || tap.forged() == 0) && std::chrono::steady_clock::now() < give_up) {
      tap.poll(DDS_MSECS(100), [&](const hexnav::bridge::TapSample& t) {
        if (t.valid) (static_cast<const hexnav_msg_ExecutiveStatus*>(t.sample)->vehicle_id == 1 ? v1 : v2) += 1;
      });
    }
    std::fprintf(stderr, "tap (observer): executive_status of vehicle 1 delivered %llu, of vehicle 2 delivered %llu, dropped as forged %llu\n",
                 v1, v2, tap.forged());
    return v1 > 0 && v2 == 0 && tap.forged() > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tap: %s\n", e.what());
    return 3;
  }
}

// vehicle-1's key speaking for vehicle 2 (issue 21): states keyed vehicle 2 with a huge seq (the
// real ones would then be stale), in range, written in v1 (its only partition) every 5 ms until
// `stop`.
int run_state_forger(int domain, const dds::Credentials& cred, const fs::path& stop) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_VehicleState> state(p, dds::profile::vehicle_state());
    dds::Writer<hexnav_msg_VehicleState> forged(p, state, dds::profile::vehicle_state(), "v1");
    hexnav_msg_VehicleState st{};
    st.vehicle_id = 2;
    st.seq = 1ULL << 40;
    st.x_m = 100.0;
    st.y_m = 100.0;
    st.v_mps = 10.0;
    const auto give_up = std::chrono::steady_clock::now() + 300s;
    while (!stopped(stop) && std::chrono::steady_clock::now() < give_up) {
      ++st.seq;
      st.stamp_ns += 100'000'000;
      forged.write(st);
      std::this_thread::sleep_for(5ms);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forger: %s\n", e.what());
    return 3;
  }
}

// An observer of vehicle `id`'s executive (its status in v<id>, writer checked) until `stop`.
// forged: 0 when a status of it counted rejected states and named the forgery of vehicle 2's
// states; not forged: 0 when it sent statuses and none counted a rejected state.
int run_status_watch(int domain, const dds::Credentials& cred, const fs::path& stop, std::uint32_t id, bool forged) {
  try {
    dds::Participant p(domain, &cred);
    dds::Topic<hexnav_msg_ExecutiveStatus> status(p, dds::profile::executive_status());
    dds::WriterPartitions writers;
    dds::Reader<hexnav_msg_ExecutiveStatus> r(p, status, dds::profile::executive_status(), "v" + std::to_string(id), writers);
    std::uint64_t rejected = 0;
    long statuses = 0;
    bool named = false;
    std::string last;
    const std::string why = "vehicle_state (v2): its writer is not in partition v2";
    const auto take = [&] {
      r.take_each([&](const hexnav_msg_ExecutiveStatus& m, const dds_sample_info_t& i) {
        if (!i.valid_data || m.vehicle_id != id || !writers.writer_in(i, dds::WriterPartitions::Prefix::vehicle, id)) return;
        ++statuses;
        rejected = std::max(rejected, m.rejected_states);
        last = m.last_error;
        named = named || last.find(why) != std::string::npos;
      });
    };
    const auto give_up = std::chrono::steady_clock::now() + 300s;
    while (!stopped(stop) && std::chrono::steady_clock::now() < give_up) {
      take();
      std::this_thread::sleep_for(20ms);
    }
    take();
    std::fprintf(stderr, "watch: executive-%u's status (%ld): rejected states up to %llu, forgery named %d (last error: %s)\n", id,
                 statuses, static_cast<unsigned long long>(rejected), named ? 1 : 0, last.c_str());
    if (!forged) return statuses > 0 && rejected == 0 ? 0 : 1;
    return rejected > 0 && named ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "watch: %s\n", e.what());
    return 3;
  }
}


}  // namespace

TEST_CASE("vehicles are separated: executive-1 cannot command vehicle 2, vehicle-1 cannot speak for vehicle 2 or threat source 2",
          "[dds][security][separation]") {
  Services s(126);
  const dds::Credentials exec_cred = role("executive-1");
  const dds::Credentials vehicle_cred = role("vehicle-1");
  const dds::Credentials sim_cred = role("sim-1");
  const fs::path writers_stop = s.dir / "writers.stop";
  const fs::path sim_stop = s.dir / "sim.stop";
  Party vehicle(writers_stop, [&] { return run_separated_vehicle(s.domain, vehicle_cred, writers_stop); });
  const fs::path exec_stop = s.dir / "exec.stop";
  Party exec(exec_stop, [&] { return run_separated_executive(s.domain, exec_cred, exec_stop); });
  Party sim(sim_stop, [&] { return run_separated_sim(s.domain, sim_cred); });
  const dds::Credentials observer_cred = role("observer");
  const fs::path tap_stop = s.dir / "tap.stop";
  Party tap(tap_stop, [&] { return run_separated_tap(s.domain, observer_cred); });
  // The mission planner, secured as its role: executive-1's replan request for vehicle 2 is
  // rejected, naming why (its log), within 60 s.
  std::map<std::string, std::string> env = dds_env();
  env.erase("HEXNAV_PLAIN");
  Process planner(bin("hexnav-mission-planner"), {"--domain", "126", "--security", (credentials() / "mission-planner").string()},
                  s.dir / "planner.log", env);
  const std::string forged_replan = "replan_request(vehicle 2, request 77): its writer is not in partition v2";
  const auto planner_give_up = std::chrono::steady_clock::now() + 60s;
  while (read_text(s.dir / "planner.log").find(forged_replan) == std::string::npos &&
         std::chrono::steady_clock::now() < planner_give_up) {
    std::this_thread::sleep_for(50ms);
  }
  INFO(read_text(s.dir / "planner.log"));
  CHECK(read_text(s.dir / "planner.log").find(forged_replan) != std::string::npos);
  // In this order: the simulator ends by itself once vehicle 1's reader has taken executive-1's
  // commands; executive-1 then stops writing them once it has judged vehicle-1's samples; then
  // vehicle-1 stops.
  CHECK(sim.finish() == 0);
  CHECK(tap.finish() == 0);
  CHECK(exec.finish() == 0);
  CHECK(vehicle.finish() == 0);
}

// In lockstep an executive reads its own vehicle's states only, in its partition (the others come
// in its clock): the forgery, written in v1, never reaches executive-2; executive-1 gets it in v1
// and rejects it, its writer not speaking for vehicle 2.
TEST_CASE("vehicles are separated in the real executive: vehicle-1's key writing vehicle 2's states during a secured lockstep "
          "fleet mission never reaches vehicle 2's executive, is rejected by vehicle 1's and changes no flight",
          "[dds][security][separation][fleet]") {
  Services s(127);
  const std::string scen = scenario("fleet-corridor-2");
  const dds::Credentials vehicle_cred = role("vehicle-1");
  const dds::Credentials observer_cred = role("observer");
  const fs::path forger_stop = s.dir / "forger.stop";
  const fs::path watch_stop = s.dir / "watch.stop";
  const fs::path watch2_stop = s.dir / "watch2.stop";
  Party forger(forger_stop, [&] { return run_state_forger(s.domain, vehicle_cred, forger_stop); });
  Party watch(watch_stop, [&] { return run_status_watch(s.domain, observer_cred, watch_stop, 1, true); });
  Party watch2(watch2_stop, [&] { return run_status_watch(s.domain, observer_cred, watch2_stop, 2, false); });
  std::map<std::string, std::string> env = dds_env();
  env.erase("HEXNAV_PLAIN");
  Process mission(bin("hexnav"), {"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain", "127", "--keep-logs",
                                  "--secure", credentials().string()},
                  s.dir / "mission.log", env);
  const auto st = mission.wait_exit(300s);
  INFO(fleet_logs(s, s.dir / "mission" / "logs", 2) << read_text(s.dir / "mission.log"));
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  CHECK(forger.finish() == 0);
  // executive-1 counted the forged states as rejected and said why (its status); executive-2
  // never had one to reject
  CHECK(watch.finish() == 0);
  CHECK(watch2.finish() == 0);
  // and flew as without them: hexnav fly's fleet, byte for byte (the same replans)
  check_same_fleet(s.dir / "mission", fly_fleet(s, scen));
  const json m = summary(s.dir / "mission");
  const json f = summary(s.dir / "fly");
  for (std::size_t i = 0; i < f.at("vehicles").size(); ++i) {
    if (f.at("vehicles")[i].contains("replans")) CHECK(m.at("vehicles")[i].at("replans") == f.at("vehicles")[i].at("replans"));
  }
}
