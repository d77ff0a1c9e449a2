// Shared by the input stage's test files (input_stage_test, input_stage_command_test): a Stage
// that builds samples in memory and offers them to an InputStage, no domain.
#pragma once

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

namespace hexnav::executive::input_test {

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::adapter;


inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Stage {
  MissionChannel channel;
  std::unique_ptr<EventRing> events = std::make_unique<EventRing>();
  ExecutiveRun run{kMaxThreats};  // the service's: outlives the stage
  InputStage in;
  test::OpenWorld world;
  explicit Stage(bool by_arrival = false) : in(1, by_arrival, 1024, channel, *events, run) {}

  void post_mission(std::uint64_t id) {
    dds::Sample<hexnav_msg_MissionRequest> r;
    r->vehicle_id = 1;
    r->mission_id = id;
    REQUIRE_FALSE(dds::set_scenario_fields(*r, world.scenario));
    auto m = build_mission(*r);
    REQUIRE(m.ok());
    channel.missions.post(std::move(*m));
  }
  void path(std::uint64_t mission, std::uint32_t plan, const std::vector<Vec2>& nodes, bool valid = true) {
    hexnav_msg_GlobalPath& g = in.path_slot();
    g.vehicle_id = 1;
    g.mission_id = mission;
    g.plan_id = plan;
    g.status = hexnav_msg_PLAN_OK;
    REQUIRE(g.key_nodes_m._maximum >= nodes.size());
    g.key_nodes_m._length = static_cast<std::uint32_t>(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) g.key_nodes_m._buffer[i] = {nodes[i].x, nodes[i].y};
    in.offer_path(valid);
  }
  void threat(std::int32_t id, Vec2 c, double r, std::uint64_t gen, dds_instance_state_t state = DDS_IST_ALIVE,
              std::uint32_t source = 1) {
    hexnav_msg_ThreatReport t{};
    t.source_id = source;
    t.threat_id = id;
    t.center_m = {c.x, c.y};
    t.radius_m = r;
    t.generation = gen;
    dds_sample_info_t info{};
    info.valid_data = state == DDS_IST_ALIVE;
    info.instance_state = state;
    in.offer_threat(t, info);
  }
  hexnav_msg_VehicleState state(std::uint64_t seq, std::int64_t stamp_ns = 0) const {
    const VehicleState s = world.start_state();
    hexnav_msg_VehicleState m{};
    m.vehicle_id = 1;
    m.seq = seq;
    m.stamp_ns = stamp_ns;
    m.x_m = s.position_m.x;
    m.y_m = s.position_m.y;
    m.heading_rad = s.heading_rad;
    return m;
  }
  std::vector<LoopEvent::Kind> drain_events() {
    std::vector<LoopEvent::Kind> k;
    LoopEvent e;
    while (events->pop(e)) k.push_back(e.kind);
    return k;
  }
};


}  // namespace hexnav::executive::input_test
