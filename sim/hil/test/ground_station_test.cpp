// The ground-station role (ground_station.hpp) against a peer playing the planner and the
// executive, on DDS domains 143..145 and 149: the MissionRequest it writes, the answers, requests and
// statuses it keeps (this vehicle and mission only) and the replan event it makes of them.
#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/hil/ground_station.hpp"
#include "library.hpp"
#include "unit_support.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::hil;
using hexnav::hil::test::eventually;
using hexnav::hil::test::Sides;

namespace {

SimOptions options(std::uint64_t mission) {
  SimOptions o;
  o.vehicle_id = 1;
  o.mission_id = mission;
  o.seed = 7;
  o.algo = Algorithm::caco;
  return o;
}

void write_path(Writer<hexnav_msg_GlobalPath>& w, std::uint32_t vehicle, std::uint64_t mission, std::uint32_t plan_id,
                hexnav_msg_PlanStatus status, const std::vector<Cell>& cells, const std::string& reason,
                double gap_pct = -1.0, bool deadline_hit = false) {
  Sample<hexnav_msg_GlobalPath> m;
  m->gap_pct = gap_pct;
  m->optimum_cost = gap_pct >= 0.0 ? 10.0 : -1.0;
  m->deadline_hit = deadline_hit;
  m->vehicle_id = vehicle;
  m->mission_id = mission;
  m->plan_id = plan_id;
  m->status = status;
  set_bounded(m->reason, reason);
  m->runtime_ms = 1.5 * plan_id;
  reserve(m->cells, static_cast<uint32_t>(cells.size()));
  m->cells._length = static_cast<uint32_t>(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) m->cells._buffer[i] = {cells[i].row, cells[i].col};
  REQUIRE(w.write(*m) == 0);
}

// The peer's writers and a way to send one sample and wait until the station has taken it (the
// topics keep the last sample per vehicle: one at a time).
struct Peer {
  // ws on the station's participant: it waits for what the station's readers have.
  Peer(const SimTopics& t, const SimTopics& sim, GroundStation& station)
      : gs(station),
        ws(sim.participant),
        paths(t.participant, t.path, profile::global_path()),
        requests(t.participant, t.request, profile::replan_request()),
        status(t.participant, t.status, profile::executive_status()) {}
  void settle() {
    ++sent;
    REQUIRE(eventually(ws, [&] {
      gs.take();
      return gs.taken() == sent;
    }));
  }
  GroundStation& gs;
  WaitSet ws;
  Writer<hexnav_msg_GlobalPath> paths;
  Writer<hexnav_msg_ReplanRequest> requests;
  Writer<hexnav_msg_ExecutiveStatus> status;
  unsigned long long sent = 0;
};

}  // namespace

TEST_CASE("ground station: the MissionRequest carries the scenario as typed fields", "[hil][ground][dds]") {
  Sides sides(143);
  const Scenario s = hexnav::test::load("u-trap-20");
  const SimOptions first = options(5);
  SimOptions second = options(6);
  second.vehicle_id = 2;
  second.algo = Algorithm::exact;
  second.replan_deadline_ms = 30.0;
  GroundStation a(sides.sim, first);
  GroundStation b(sides.sim, second);
  Reader<hexnav_msg_MissionRequest> missions(sides.peer.participant, sides.peer.mission, profile::mission_request());
  WaitSet ws(sides.peer.participant);
  ws.attach(missions.data_condition(), 1);
  a.send_mission(s);
  b.send_mission(s);
  std::map<std::uint32_t, Result<Scenario>> got;
  std::map<std::uint32_t, std::string> name_of, source_of;
  std::map<std::uint32_t, std::pair<std::uint64_t, hexnav_msg_PlanAlgorithm>> id_of;
  std::map<std::uint32_t, double> deadline_of;
  std::map<std::uint32_t, std::uint32_t> fleet_of;
  REQUIRE(eventually(ws, [&] {
    missions.take_each([&](const hexnav_msg_MissionRequest& r, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      got.insert_or_assign(r.vehicle_id, scenario_from_request(r));
      name_of[r.vehicle_id] = r.name != nullptr ? r.name : "";
      source_of[r.vehicle_id] = r.source != nullptr ? r.source : "";
      id_of[r.vehicle_id] = {r.mission_id, r.algorithm};
      deadline_of[r.vehicle_id] = r.replan_deadline_ms;
      fleet_of[r.vehicle_id] = r.fleet._length;
      CHECK(r.seed == 7);
      CHECK(r.stamp_ns > 0);
    });
    return got.size() == 2;
  }));
  CHECK(id_of[1] == std::make_pair(std::uint64_t{5}, hexnav_msg_ALGO_CACO));
  CHECK(id_of[2] == std::make_pair(std::uint64_t{6}, hexnav_msg_ALGO_EXACT));
  CHECK(deadline_of[1] == 0.0);  // the planner's default
  CHECK(deadline_of[2] == 30.0);
  for (std::uint32_t v : {1u, 2u}) {
    INFO("vehicle " << v);
    CHECK(name_of[v] == "u-trap-20");
    CHECK(source_of[v] == s.source);
    CHECK(fleet_of[v] == 0);  // one vehicle: no fleet
    REQUIRE(got.at(v).ok());
    CHECK(got.at(v)->start == s.start);
    CHECK(got.at(v)->goal == s.goal);
    CHECK(got.at(v)->map.grid().rows() == s.map.grid().rows());
    CHECK(got.at(v)->map.free_count() == s.map.free_count());
    CHECK(got.at(v)->threats.size() == s.threats.size());
    CHECK(got.at(v)->separation_m == s.separation_m);
  }
}

TEST_CASE("ground station: a fleet member's MissionRequest has its own start and goal and every member", "[hil][ground][dds]") {
  Sides sides(149);
  const Scenario s = hexnav::test::load("fleet-corridor-2");
  REQUIRE(s.vehicles.size() == 2);
  SimOptions one = options(8), two = options(8);
  two.vehicle_id = 2;
  GroundStation a(sides.sim, one);
  GroundStation b(sides.sim, two);
  Reader<hexnav_msg_MissionRequest> missions(sides.peer.participant, sides.peer.mission, profile::mission_request());
  WaitSet ws(sides.peer.participant);
  ws.attach(missions.data_condition(), 1);
  a.send_mission(s);
  b.send_mission(s);
  std::map<std::uint32_t, Result<Scenario>> got;
  std::map<std::uint32_t, std::vector<FleetVehicle>> members;
  REQUIRE(eventually(ws, [&] {
    missions.take_each([&](const hexnav_msg_MissionRequest& r, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      got.insert_or_assign(r.vehicle_id, scenario_from_request(r));
      members[r.vehicle_id] = fleet_of(r);
      CHECK(r.separation_m == s.separation_m);
    });
    return got.size() == 2;
  }));
  for (std::size_t i = 0; i < 2; ++i) {
    const auto v = static_cast<std::uint32_t>(s.vehicles[i].id);
    INFO("vehicle " << v);
    REQUIRE(got.at(v).ok());
    // The vehicle's part of the fleet (vehicle_scenario's), as the planner and executive take it.
    CHECK(got.at(v)->start == s.vehicles[i].start);
    CHECK(got.at(v)->goal == s.vehicles[i].goal);
    CHECK_FALSE(got.at(v)->is_fleet());
    REQUIRE(members.at(v).size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(members.at(v)[k].id == s.vehicles[k].id);
      CHECK(members.at(v)[k].start == s.vehicles[k].start);
      CHECK(members.at(v)[k].goal == s.vehicles[k].goal);
      CHECK(members.at(v)[k].launch_s == s.vehicles[k].launch_s);
    }
  }
  // A vehicle that is not one of the fleet's: the station refuses to send, naming it.
  SimOptions stranger = options(8);
  stranger.vehicle_id = 9;
  GroundStation c(sides.sim, stranger);
  CHECK_THROWS_WITH(c.send_mission(s), Catch::Contains("vehicle_id: 9 is not one of") && Catch::Contains("fleet-corridor-2"));
}

TEST_CASE("ground station: keeps this mission's answers and requests only, and makes the replan event of them", "[hil][ground][dds]") {
  Sides sides(144);
  const Scenario s = hexnav::test::load("u-trap-20");
  const SimOptions o = options(11);
  GroundStation gs(sides.sim, o);
  Peer peer(sides.peer, sides.sim, gs);
  gs.attach(peer.ws);
  const std::vector<Cell> plan{s.start, s.goal};
  const Cell free_cell = s.start;
  write_path(peer.paths, 1, 11, 1, hexnav_msg_PLAN_OK, plan, "");
  peer.settle();
  REQUIRE(gs.answer(1));
  CHECK(gs.answer(1)->cells == plan);
  CHECK(gs.answer(1)->runtime_ms == 1.5);
  CHECK_FALSE(gs.answer(1)->gap_pct);  // -1: no certificate
  CHECK_FALSE(gs.answer(1)->deadline_hit);
  CHECK(gs.newest_plan() == 1);
  write_path(peer.paths, 1, 12, 4, hexnav_msg_PLAN_OK, plan, "");  // another mission
  peer.settle();
  write_path(peer.paths, 2, 11, 5, hexnav_msg_PLAN_OK, plan, "");  // another vehicle
  peer.settle();
  CHECK_FALSE(gs.answer(4));
  CHECK_FALSE(gs.answer(5));
  CHECK(gs.newest_plan() == 1);
  write_path(peer.paths, 1, 11, 2, hexnav_msg_PLAN_NO_PATH, {}, "the goal is covered");
  peer.settle();
  CHECK(gs.answered(1));  // plan 2 answers request 1
  CHECK_FALSE(gs.answered(2));
  CHECK(gs.newest_plan() == 2);

  Sample<hexnav_msg_ReplanRequest> r;
  r->vehicle_id = 1;
  r->mission_id = 11;
  r->request_id = 1;
  r->reason = *executive::adapter::to_replan_msg(executive::Reason::key_node_covered);
  r->from_m = {s.map.grid().center(free_cell).x + 1.0, s.map.grid().center(free_cell).y};
  REQUIRE(peer.requests.write(*r) == 0);
  peer.settle();
  r->mission_id = 12;
  r->request_id = 2;
  REQUIRE(peer.requests.write(*r) == 0);
  peer.settle();
  REQUIRE(gs.request(1));
  CHECK_FALSE(gs.request(2));
  CHECK(gs.request(1)->reason == executive::Reason::key_node_covered);

  const flight::ReplanEvent ev = gs.replan_event(1, 4.5, s.map);
  CHECK(ev.t_s == 4.5);
  CHECK(ev.reason == executive::Reason::key_node_covered);
  CHECK(ev.from == free_cell);
  CHECK_FALSE(ev.ok);
  CHECK(ev.message == "the goal is covered");
  CHECK(ev.planner_ms == 3.0);
  CHECK_FALSE(ev.gap_pct);
  // A path the deadline cut short: the event carries its certificate.
  write_path(peer.paths, 1, 11, 3, hexnav_msg_PLAN_OK, plan, "", 1.25, true);
  peer.settle();
  REQUIRE(gs.answer(3));
  CHECK(gs.answer(3)->gap_pct == 1.25);
  CHECK(gs.answer(3)->deadline_hit);
  const flight::ReplanEvent cut = gs.replan_event(2, 5.0, s.map);
  CHECK(cut.ok);
  CHECK(cut.gap_pct == 1.25);
  CHECK(cut.deadline_hit);
  const flight::ReplanEvent none = gs.replan_event(3, 6.0, s.map);
  CHECK_FALSE(none.ok);
  CHECK(none.message == "no answer before the flight ended");
  CHECK(none.reason == executive::Reason::none);
}

TEST_CASE("ground station: the executive's last status says whether it flies this mission, counters from this mission's", "[hil][ground][dds]") {
  Sides sides(145);
  const SimOptions o = options(21);
  GroundStation gs(sides.sim, o);
  Peer peer(sides.peer, sides.sim, gs);
  gs.attach(peer.ws);
  CHECK_FALSE(gs.executive_has_plan());
  hexnav_msg_ExecutiveStatus st{};
  st.vehicle_id = 1;
  st.mission_id = 21;
  st.plan_id = 0;
  REQUIRE(peer.status.write(st) == 0);
  peer.settle();
  CHECK(gs.executive().seen);
  CHECK_FALSE(gs.executive_has_plan());  // no plan yet
  st.plan_id = 1;
  st.sync_timeouts = 3;
  st.stale_ticks = 4;
  st.rejected_states = 5;
  st.rejected_threats = 6;
  st.rejected_paths = 7;
  st.realtime_sched = true;
  REQUIRE(peer.status.write(st) == 0);
  peer.settle();
  CHECK(gs.executive_has_plan());
  st.mission_id = 22;  // it moved on to another mission
  st.stale_ticks = 99;
  REQUIRE(peer.status.write(st) == 0);
  peer.settle();
  CHECK_FALSE(gs.executive_has_plan());
  const ExecutiveReport& e = gs.executive();
  CHECK(e.have_status);
  CHECK(e.mission_id == 22);
  CHECK(e.sync_timeouts == 3);
  CHECK(e.stale_ticks == 4);
  CHECK(e.rejected_states == 5);
  CHECK(e.rejected_threats == 6);
  CHECK(e.rejected_paths == 7);
  CHECK(e.realtime_sched);
}
