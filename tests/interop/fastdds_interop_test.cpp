// Another vendor against hexnav's services (docs/dds.md#interoperability): a Fast DDS 2.9
// participant whose C++ types fastddsgen made from idl/ alone reads every topic of a lockstep
// mission flown by the three services (late join of the durable state included), and a
// ThreatReport it writes is one the executive knows and flies around.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "executive_statusPubSubTypes.h"
#include "fastdds.hpp"
#include "global_pathPubSubTypes.h"
#include "mission_requestPubSubTypes.h"
#include "planner_statusPubSubTypes.h"
#include "replan_requestPubSubTypes.h"
#include "services.hpp"
#include "sim_clockPubSubTypes.h"
#include "threat_reportPubSubTypes.h"
#include "vehicle_statePubSubTypes.h"
#include "velocity_commandPubSubTypes.h"

using namespace hexnav::test;
using hexnav::interop::Collector;
using hexnav::interop::Durability;
using hexnav::interop::FastParticipant;
using hexnav::interop::FastWriter;
using hexnav::interop::reader_qos;
namespace m = hexnav::msg;

namespace {

// Wire enums compare as integers (a Fast DDS enum from the wire may hold any value).
template <class E>
int as_int(E e) {
  return static_cast<int>(e);
}

// The 9 topics a mission carries (flight_command only when a ground station commands).
struct MissionReaders {
  explicit MissionReaders(FastParticipant& p)
      : mission(p, "hexnav/mission_request", reader_qos(Durability::durable)),
        path(p, "hexnav/global_path", reader_qos(Durability::durable)),
        replan(p, "hexnav/replan_request", reader_qos(Durability::durable)),
        threat(p, "hexnav/threat_report", reader_qos(Durability::durable)),
        state(p, "hexnav/vehicle_state", reader_qos(Durability::stream)),
        command(p, "hexnav/velocity_command", reader_qos(Durability::stream)),
        clock(p, "hexnav/sim_clock", reader_qos(Durability::stream)),
        exec_status(p, "hexnav/executive_status", reader_qos(Durability::durable)),
        planner_status(p, "hexnav/planner_status", reader_qos(Durability::durable)) {}

  Collector<m::MissionRequest, m::MissionRequestPubSubType> mission;
  Collector<m::GlobalPath, m::GlobalPathPubSubType> path;
  Collector<m::ReplanRequest, m::ReplanRequestPubSubType> replan;
  Collector<m::ThreatReport, m::ThreatReportPubSubType> threat;
  Collector<m::VehicleState, m::VehicleStatePubSubType> state;
  Collector<m::VelocityCommand, m::VelocityCommandPubSubType> command;
  Collector<m::SimClock, m::SimClockPubSubType> clock;
  Collector<m::ExecutiveStatus, m::ExecutiveStatusPubSubType> exec_status;
  Collector<m::PlannerStatus, m::PlannerStatusPubSubType> planner_status;
};

// The key node half-way along the list (start and goal excluded when there are others).
m::Point2 middle_key_node(const std::vector<m::Point2>& nodes) { return nodes[nodes.size() / 2]; }

// The trajectory's closest approach to a point, and the number of samples (trajectory.csv: t_s,x_m,y_m,...).
std::pair<double, std::size_t> closest_approach(const fs::path& csv, double x, double y) {
  std::istringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);
  double best = std::numeric_limits<double>::infinity();
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string t, xs, ys;
    if (!std::getline(ls, t, ',') || !std::getline(ls, xs, ',') || !std::getline(ls, ys, ',')) continue;
    best = std::min(best, std::hypot(std::stod(xs) - x, std::stod(ys) - y));
    ++n;
  }
  return {best, n};
}

}  // namespace

TEST_CASE("a Fast DDS reader with types from idl/ alone reads all nine topics of a lockstep mission and late-joins its durable state",
          "[interop][fastdds]") {
  Services s(191);
  FastParticipant fp(191);
  MissionReaders r(fp);
  const std::string scen = scenario("terrain-20-popups");  // pop-ups, one replan

  auto planner = s.planner();
  auto sim = s.sim(scen);
  // The streams are volatile: be matched with the simulator and the planner before anything
  // flies (the simulator waits for an executive, which is not there yet).
  const bool matched = eventually(
      [&] {
        return r.mission.matched() == 1 && r.path.matched() == 1 && r.threat.matched() == 1 && r.state.matched() == 1 &&
               r.clock.matched() == 1 && r.planner_status.matched() == 1;
      },
      60s);
  INFO(s.logs());
  REQUIRE(matched);
  // Matched on our side; on theirs once their durable samples arrive (a Cyclone writer sends
  // to a reader it has discovered itself).
  // The simulator writes its request again each second until the executive is ready (sim/hil clock.hpp
  // wait_for_repeating): one or more samples of it, every one of this mission.
  REQUIRE(eventually([&] { return r.mission.count() >= 1 && r.path.count() == 1 && r.planner_status.count() >= 1; }, 60s));
  auto exec = s.executive();
  REQUIRE(eventually([&] { return r.command.matched() == 1 && r.replan.matched() == 1 && r.exec_status.matched() == 1; }, 60s));

  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json summ = summary(s.dir / "mission");
  CHECK(summ.at("reached") == true);
  CHECK(summ.at("replans") == 1);
  // The last samples of every stream arrive (reliable); the executive's final status says arrived.
  REQUIRE(eventually(
      [&] {
        const auto c = r.clock.samples();
        const auto e = r.exec_status.samples();
        return !c.empty() && as_int(c.back().state()) == as_int(m::SIM_FINISHED) && !e.empty() &&
               as_int(e.back().mode()) == as_int(m::MODE_ARRIVED);
      },
      60s));

  // Every topic, every sample sane.
  const auto missions = r.mission.samples();
  REQUIRE_FALSE(missions.empty());
  for (const auto& m : missions) CHECK(m.mission_id() == missions[0].mission_id());  // written again, never another
  CHECK(missions[0].vehicle_id() == 1);
  CHECK(missions[0].mission_id() > 0);
  CHECK(missions[0].seed() == 1);
  CHECK(missions[0].replan_deadline_ms() == 0);  // the planner's default
  // The mission's typed fields (no scenario text on the wire): terrain-20-popups' map and its five
  // threat zones; pop-ups are the simulator's and are not sent.
  CHECK(missions[0].name() == "terrain-20-popups");
  CHECK(missions[0].source().find("terrain-20-popups.yaml") != std::string::npos);
  CHECK(as_int(missions[0].layout()) == as_int(m::LAYOUT_HEX));
  CHECK(missions[0].rows() == 20);
  CHECK(missions[0].cols() == 20);
  CHECK(missions[0].spacing_m() == 1000.0);
  CHECK_FALSE(missions[0].obstacles().empty());
  REQUIRE(missions[0].threats().size() == 5);
  CHECK(std::string(missions[0].threats()[0].name().c_str()) == "radar-1");
  CHECK(missions[0].fleet().empty());
  CHECK(missions[0].separation_m() == 150.0);
  const std::uint64_t mission_id = missions[0].mission_id();

  const auto paths = r.path.samples();
  REQUIRE(paths.size() >= 2);  // plan 1, then the replan's answer
  for (const auto& p : paths) {
    CHECK(p.mission_id() == mission_id);
    CHECK(as_int(p.status()) == as_int(m::PLAN_OK));
    CHECK(p.key_nodes_m().size() >= 2);
    CHECK(p.key_nodes_m().size() == p.key_node_cells().size());
    CHECK(p.cells().size() >= p.key_nodes_m().size());
    CHECK(p.cost() > 0);
    CHECK(p.algorithm().to_string() == "icaco");
    // The certificate (docs/mission-planner.md#anytime-replans): ICACO's gap to the exact
    // optimum; lockstep replans have no deadline.
    CHECK(p.gap_pct() >= 0);
    CHECK(p.optimum_cost() > 0);
    CHECK(p.optimum_cost() <= p.cost() * (1 + 1e-9));
    CHECK_FALSE(p.deadline_hit());
    // What flies (docs/mission-planner.md#what-flies): ICACO's plan or the exact path, and why;
    // the fewest turns of an optimal path.
    const std::string flown = p.flown().to_string();
    CHECK((flown == "icaco" || flown == "exact"));
    CHECK_FALSE(p.flown_why().to_string().empty());
    CHECK(p.optimum_turns() >= 0);
  }
  CHECK(paths.front().plan_id() == 1);
  CHECK(paths.back().plan_id() == 2);

  const auto replans = r.replan.samples();
  REQUIRE(replans.size() == 1);
  CHECK(replans[0].mission_id() == mission_id);
  CHECK(replans[0].request_id() == 1);
  CHECK_FALSE(replans[0].avoid().empty());

  const auto threats = r.threat.samples();
  REQUIRE_FALSE(threats.empty());
  for (std::size_t i = 0; i < threats.size(); ++i) {
    CHECK(threats[i].name().to_string().rfind("popup-", 0) == 0);
    CHECK(threats[i].radius_m() > 0);
    CHECK(threats[i].generation() == i + 1);
  }
  // The simulator disposes its threats at the end: Fast DDS sees the notices.
  CHECK(eventually([&] { return r.threat.not_alive() == threats.size(); }, 30s));

  const auto states = r.state.samples();
  const auto clocks = r.clock.samples();
  const auto commands = r.command.samples();
  REQUIRE(states.size() > 100);
  for (std::size_t i = 1; i < states.size(); ++i) {
    // Never back; a state sent again (lockstep's hand-over) is the same sample, seq and stamp.
    REQUIRE(states[i].seq() >= states[i - 1].seq());
    REQUIRE(states[i].stamp_ns() >= states[i - 1].stamp_ns());
    if (states[i].seq() == states[i - 1].seq()) REQUIRE(states[i].stamp_ns() == states[i - 1].stamp_ns());
  }
  for (const auto& v : states) {
    REQUIRE(v.vehicle_id() == 1);
    REQUIRE(std::isfinite(v.x_m()));
    REQUIRE(std::isfinite(v.y_m()));
    REQUIRE(v.v_mps() >= 0);
  }
  REQUIRE(clocks.size() > 100);
  // Never back; the same tick twice when the simulator sent an overdue tick again (lockstep's hand-over).
  for (std::size_t i = 1; i < clocks.size(); ++i) REQUIRE(clocks[i].tick() >= clocks[i - 1].tick());
  for (const auto& c : clocks) {
    REQUIRE(c.period_ns() == 100'000'000);
    REQUIRE(c.stamp_ns() == static_cast<std::int64_t>(c.tick()) * c.period_ns());
    REQUIRE(c.mission_id() == mission_id);
  }
  REQUIRE(commands.size() > 100);
  // Never back; an answer sent again for the simulator's repeat carries its tick again.
  for (std::size_t i = 1; i < commands.size(); ++i) REQUIRE(commands[i].tick() >= commands[i - 1].tick());
  for (const auto& c : commands) {
    REQUIRE(as_int(c.mode()) >= as_int(m::MODE_IDLE));
    REQUIRE(as_int(c.mode()) <= as_int(m::MODE_ABORTED));
    REQUIRE(std::isfinite(c.v_mps()));
  }
  const std::size_t rows = closest_approach(s.dir / "mission" / "trajectory.csv", 0, 0).second;
  const auto statuses = r.exec_status.samples();
  CHECK(statuses.back().mission_id() == mission_id);
  CHECK(statuses.back().plan_id() == 2);
  CHECK(statuses.back().replans() == 1);
  const auto pstatuses = r.planner_status.samples();
  REQUIRE_FALSE(pstatuses.empty());
  CHECK(eventually([&] { return r.planner_status.samples().back().replans() == 1; }, 30s));

  // Late join: a second Fast DDS participant, after the flight, gets the durable state the
  // planner and executive still hold (their last sample per instance).
  FastParticipant late(191);
  Collector<m::GlobalPath, m::GlobalPathPubSubType> late_path(late, "hexnav/global_path", reader_qos(Durability::durable));
  Collector<m::ReplanRequest, m::ReplanRequestPubSubType> late_replan(late, "hexnav/replan_request", reader_qos(Durability::durable));
  Collector<m::ExecutiveStatus, m::ExecutiveStatusPubSubType> late_status(late, "hexnav/executive_status",
                                                                          reader_qos(Durability::durable));
  REQUIRE(eventually([&] { return late_path.count() >= 1 && late_replan.count() >= 1 && late_status.count() >= 1; }, 60s));
  CHECK(late_path.samples().back().plan_id() == 2);
  CHECK(late_path.samples().back().key_nodes_m().size() == paths.back().key_nodes_m().size());
  CHECK(late_replan.samples().back().request_id() == 1);
  CHECK(as_int(late_status.samples().back().mode()) == as_int(m::MODE_ARRIVED));

  const std::size_t total = missions.size() + paths.size() + replans.size() + threats.size() + states.size() + clocks.size() +
                            commands.size() + statuses.size() + r.planner_status.count();
  std::printf(
      "fastdds interop (terrain-20-popups, lockstep): %zu samples read: mission_request %zu, global_path %zu, replan_request %zu, "
      "threat_report %zu (+%zu disposals), vehicle_state %zu, velocity_command %zu, sim_clock %zu, executive_status %zu, "
      "planner_status %zu; trajectory rows %zu; late join: global_path %zu, replan_request %zu, executive_status %zu\n",
      total, missions.size(), paths.size(), replans.size(), threats.size(), r.threat.not_alive(), states.size(), commands.size(),
      clocks.size(), statuses.size(), r.planner_status.count(), rows, late_path.count(), late_replan.count(), late_status.count());
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}

TEST_CASE("a ThreatReport written by Fast DDS on the planned path is known to the executive, which flies around it",
          "[interop][fastdds]") {
  const std::string scen = scenario("terrain-20");  // no pop-ups of its own: the only one is ours
  // The plan the mission will fly: the same scenario and seed give the same plan 1 (checked
  // below), made here by a first planner and simulator on a domain of their own.
  m::GlobalPath plan;
  {
    Services scout(194);
    FastParticipant fp(194);
    Collector<m::GlobalPath, m::GlobalPathPubSubType> paths(fp, "hexnav/global_path", reader_qos(Durability::durable));
    auto planner = scout.planner();
    auto sim = scout.sim(scen, {"--start-timeout", "120"});
    const bool planned = eventually(
        [&] {
          const auto p = paths.samples();
          return !p.empty() && p.back().plan_id() == 1 && as_int(p.back().status()) == as_int(m::PLAN_OK);
        },
        120s);
    INFO(scout.logs());
    REQUIRE(planned);
    plan = paths.samples().back();
    sim->signal(SIGTERM);
    REQUIRE(sim->wait_exit(30s).has_value());
    CHECK(planner->stop() == 0);
  }

  Services s(192);
  FastParticipant fp(192);
  Collector<m::GlobalPath, m::GlobalPathPubSubType> paths(fp, "hexnav/global_path", reader_qos(Durability::durable));
  Collector<m::ExecutiveStatus, m::ExecutiveStatusPubSubType> statuses(fp, "hexnav/executive_status", reader_qos(Durability::durable));
  FastWriter<m::ThreatReport, m::ThreatReportPubSubType> threats(fp, "hexnav/threat_report", Durability::durable);
  auto planner = s.planner();
  auto exec = s.executive();
  // A sensor of another vendor reports a threat on that plan's middle key node before take-off, and
  // the executive's reader has it (acknowledged) before the mission starts.
  const bool matched = eventually([&] { return threats.matched() == 1 && paths.matched() == 1 && statuses.matched() == 1; }, 60s);
  INFO(s.logs());
  REQUIRE(matched);
  // On the middle key node (not merely on a leg, which IDWA may skirt without a replan).
  const m::Point2 centre = middle_key_node(plan.key_nodes_m());
  const double radius_m = 400;
  m::ThreatReport t;
  t.source_id(9001);  // a source of its own: the simulator's threats (source 1) stay apart
  t.threat_id(7001);
  t.stamp_ns(0);
  t.name("fastdds-sensor-1");
  t.center_m(centre);
  t.radius_m(radius_m);
  t.generation(1);
  REQUIRE(threats.write(t));
  REQUIRE(threats.acknowledged(30));

  auto sim = s.sim(scen, {"--start-timeout", "120"});
  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  const json summ = summary(s.dir / "mission");
  CHECK(summ.at("reached") == true);
  CHECK(summ.at("violations") == 0);
  CHECK(summ.at("replans").get<int>() >= 1);
  // The executive knew it (its status counts it) and replanned around it...
  REQUIRE(eventually(
      [&] {
        const auto e = statuses.samples();
        return !e.empty() && as_int(e.back().mode()) == as_int(m::MODE_ARRIVED);
      },
      60s));
  const auto last = statuses.samples().back();
  CHECK(last.known_threats() == 1);
  CHECK(last.rejected_threats() == 0);
  CHECK(last.plan_id() >= 2);
  // The mission's plan 1 was the scout's, through the threat (the simulator's record of it);
  // the flown plan, read by Fast DDS, is another. Plan 1 itself may never reach the Fast DDS
  // reader: the planner's writer can discover that reader only after plan 2 replaced plan 1 in
  // its keep-last-1 history (a lockstep flight takes about a second), so it is checked when seen.
  CHECK(summ.at("plan").at("cost").get<double>() == plan.cost());
  const auto flown = paths.samples();
  REQUIRE(!flown.empty());
  if (flown.front().plan_id() == 1) {
    CHECK(flown.front().cost() == plan.cost());
    CHECK(flown.front().key_nodes_m() == plan.key_nodes_m());
  }
  CHECK(flown.back().plan_id() >= 2);
  CHECK(flown.back().key_nodes_m() != plan.key_nodes_m());
  // ...and the trajectory (the simulator's truth) never entered it.
  const auto [closest, rows] = closest_approach(s.dir / "mission" / "trajectory.csv", centre.x_m(), centre.y_m());
  REQUIRE(rows > 100);
  CHECK(closest > radius_m);
  std::printf("fastdds threat at (%.0f, %.0f) m, radius %.0f m, on plan 1's path: flown around, closest approach %.0f m, %s replans, "
              "0 violations\n",
              centre.x_m(), centre.y_m(), radius_m, closest, summ.at("replans").dump().c_str());
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}
