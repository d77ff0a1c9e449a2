// ROS 2 names (docs/dds.md#ros-2-names): with --ros2-names the services also publish their
// status and state as ROS 2 does, and Fast DDS readers built the way ROS 2's default middleware
// (rmw_fastrtps) builds them read them: topics rt/hexnav/..., keyless types
// hexnav_msgs::msg::dds_::<Type>_ (generated from the keyless IDL idl/ makes, the types of
// ros2/hexnav_msgs), ROS 2's default QoS (reliable, volatile, keep last 10).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "executive_statusPubSubTypes.h"
#include "mission_requestPubSubTypes.h"
#include "fastdds.hpp"
#include "planner_status.h"
#include "ros2_executive_statusPubSubTypes.h"
#include "ros2_planner_statusPubSubTypes.h"
#include "ros2_vehicle_statePubSubTypes.h"
#include "services.hpp"
#include "vehicle_statePubSubTypes.h"

using namespace hexnav::test;
using hexnav::interop::Collector;
using hexnav::interop::Durability;
using hexnav::interop::FastParticipant;
using hexnav::interop::reader_qos;
namespace r2 = hexnav_msgs::msg::dds_;

TEST_CASE("with --ros2-names the services publish state and status that ROS 2-style Fast DDS readers read",
          "[interop][fastdds][ros2]") {
  Services s(193);
  FastParticipant fp(193);
  // ROS 2's default subscription QoS: reliable, volatile, keep last 10.
  Collector<r2::VehicleState_, r2::VehicleState_PubSubType> state(fp, "rt/hexnav/vehicle_state", reader_qos(Durability::stream, 10));
  Collector<r2::ExecutiveStatus_, r2::ExecutiveStatus_PubSubType> exec_status(fp, "rt/hexnav/executive_status",
                                                                              reader_qos(Durability::stream, 10));
  Collector<r2::PlannerStatus_, r2::PlannerStatus_PubSubType> planner_status(fp, "rt/hexnav/planner_status",
                                                                             reader_qos(Durability::stream, 10));
  // The hexnav (keyed) stream beside it, to compare what the two names carry.
  Collector<hexnav::msg::VehicleState, hexnav::msg::VehicleStatePubSubType> keyed_state(fp, "hexnav/vehicle_state",
                                                                                        reader_qos(Durability::stream));
  // The types are ROS 2's: the names rmw gives them, and no key.
  CHECK(fp.type_name("rt/hexnav/vehicle_state") == "hexnav_msgs::msg::dds_::VehicleState_");
  CHECK(fp.type_name("rt/hexnav/executive_status") == "hexnav_msgs::msg::dds_::ExecutiveStatus_");
  CHECK(fp.type_name("rt/hexnav/planner_status") == "hexnav_msgs::msg::dds_::PlannerStatus_");
  CHECK_FALSE(r2::VehicleState_::isKeyDefined());
  CHECK_FALSE(r2::ExecutiveStatus_::isKeyDefined());
  CHECK_FALSE(r2::PlannerStatus_::isKeyDefined());

  auto planner = s.planner("planner.log", {"--ros2-names"});
  auto sim = s.sim(scenario("terrain-20"), {"--ros2-names"});
  const bool matched = eventually([&] { return state.matched() == 1 && planner_status.matched() == 1 && keyed_state.matched() == 1; }, 60s);
  INFO(s.logs());
  REQUIRE(matched);
  // And on their side: the planner's status (1 Hz) arrives under its ROS 2 name, the simulator's
  // durable mission on the hexnav one (the simulator writes no state before take-off).
  Collector<hexnav::msg::MissionRequest, hexnav::msg::MissionRequestPubSubType> mission(fp, "hexnav/mission_request",
                                                                                        reader_qos(Durability::durable));
  REQUIRE(eventually([&] { return planner_status.count() >= 1 && mission.count() == 1; }, 60s));
  auto exec = s.executive({"--lockstep", "--ros2-names"});
  REQUIRE(eventually([&] { return exec_status.matched() == 1; }, 60s));

  const auto st = sim->wait_exit(300s);
  INFO(s.logs());
  REQUIRE(st.has_value());
  CHECK(*st == 0);
  CHECK(summary(s.dir / "mission").at("reached") == true);
  // Volatile: the status arrives at the executive's rate; wait for the one that says arrived.
  REQUIRE(eventually(
      [&] {
        const auto e = exec_status.samples();
        return !e.empty() && e.back().mode() == static_cast<std::int32_t>(hexnav::msg::MODE_ARRIVED);
      },
      60s));

  const auto states = state.samples();
  const auto keyed = keyed_state.samples();
  REQUIRE(states.size() > 100);
  for (std::size_t i = 1; i < states.size(); ++i) REQUIRE(states[i].seq() > states[i - 1].seq());
  for (const auto& v : states) {
    REQUIRE(v.vehicle_id() == 1);
    REQUIRE(std::isfinite(v.x_m()));
    REQUIRE(std::isfinite(v.heading_rad()));
  }
  // Both names carry the same samples: the last state on each is the same state, field for field.
  REQUIRE(eventually([&] { return !keyed_state.samples().empty() && keyed_state.samples().back().seq() == state.samples().back().seq(); },
                     30s));
  const auto a = state.samples().back();
  const auto b = keyed_state.samples().back();
  CHECK(a.stamp_ns() == b.stamp_ns());
  CHECK(a.x_m() == b.x_m());
  CHECK(a.y_m() == b.y_m());
  CHECK(a.heading_rad() == b.heading_rad());
  CHECK(a.v_mps() == b.v_mps());
  CHECK(a.omega_radps() == b.omega_radps());

  const auto e = exec_status.samples().back();
  CHECK(e.vehicle_id() == 1);
  CHECK(e.mission_id() > 0);
  CHECK(e.plan_id() == 1);
  CHECK(e.loop() == static_cast<std::int32_t>(hexnav::msg::LOOP_LOCKSTEP));
  CHECK(e.reason() == static_cast<std::int32_t>(hexnav::msg::HOLD_NONE));
  CHECK(e.cycle().cycles() > 100);
  CHECK(e.rejected_states() == 0);
  CHECK(e.last_error().to_string().empty());
  const auto p = planner_status.samples();
  REQUIRE_FALSE(p.empty());
  CHECK(p.back().planner_id() == 1);
  CHECK(p.back().missions() == 1);
  CHECK(p.back().mission_id() == e.mission_id());
  CHECK(p.back().state() == static_cast<std::int32_t>(hexnav::msg::PLANNER_READY));
  CHECK(p.back().last_flown().to_string() == "icaco");  // terrain-20: ICACO's plan is at the optimum
  CHECK_FALSE(p.back().last_flown_why().to_string().empty());
  std::printf("ros2 names (terrain-20, lockstep): rt/hexnav/vehicle_state %zu (hexnav/vehicle_state %zu), rt/hexnav/executive_status %zu, "
              "rt/hexnav/planner_status %zu\n",
              states.size(), keyed.size(), exec_status.count(), planner_status.count());
  CHECK(planner->stop() == 0);
  CHECK(exec->stop() == 0);
}
