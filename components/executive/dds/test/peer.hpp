#pragma once

// A test participant that plays the simulator and the mission planner on the executive
// service's own domain: it writes missions, paths, threats, states and clock ticks the way
// docs/dds.md says they do, and records what the executive writes.

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/executive/adapter/service.hpp"
#include "hexnav/executive/adapter/threat_changes.hpp"

namespace hexnav::executive::test {

namespace dds = hexnav::dds;
using adapter::ExecutiveService;
using adapter::LoopKind;
using adapter::ServiceOptions;

inline constexpr std::int64_t kPeriodNs = 100'000'000;

// A 12 x 12 open hex map and three key nodes (as the core's executive_test uses).
struct OpenWorld {
  Scenario scenario;
  std::vector<Vec2> path;
  OpenWorld() {
    scenario.name = "open-12";
    scenario.source = "open-12";
    scenario.map = Map(Grid(Layout::hex, 12, 12, 1000.0));
    scenario.start = {2, 1};
    scenario.goal = {8, 8};
    const Grid& g = scenario.map.grid();
    path = {g.center({2, 1}), g.center({2, 5}), g.center({8, 8})};
  }
  VehicleState start_state() const {
    VehicleState s;
    s.position_m = path[0];
    const Vec2 d = path[1] - path[0];
    s.heading_rad = std::atan2(d.y, d.x);
    return s;
  }
};

inline ServiceOptions test_options(dds_domainid_t domain, LoopKind loop = LoopKind::lockstep) {
  ServiceOptions o;
  o.domain = domain;
  o.loop = loop;
  o.rt_priority = 0;
  o.lock_memory = false;
  o.status_hz = 20.0;  // tests wait for counters in the status
  return o;
}

// Polls an in-process observable (the service's Telemetry: it has no condition to wait on)
// until it holds or the deadline passes. DDS observables are waited for on their readers'
// data conditions instead (Peer::wait_*).
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the poll interval, not a delivery guess
  }
  return pred();
}

// Secured peers (docs/security.md): the simulator's role and the mission planner's (the paths).
struct PeerCredentials {
  const dds::Credentials* sim = nullptr;
  const dds::Credentials* planner = nullptr;
};

class Peer {
 public:
  // cred: secured as the simulator (sim-N) and the planner (its own participant, for the
  // paths), every vehicle's and source's samples written in their partitions v<N> / src<N> and
  // the executive's read in every partition, as the secured services do; null: plain.
  explicit Peer(dds_domainid_t domain, std::uint32_t vehicle_id = 1, const PeerCredentials* cred = nullptr)
      : vehicle_id_(vehicle_id),
        secured_(cred != nullptr),
        p_(make_participant(domain, cred != nullptr ? cred->sim : nullptr, cred != nullptr)),
        planner_p_(cred != nullptr ? std::make_unique<dds::Participant>(domain, cred->planner) : nullptr),
        mission_t_(p_, dds::profile::mission_request()),
        mission_w_(p_, mission_t_, dds::profile::mission_request()),
        path_t_(planner_p_ ? *planner_p_ : p_, dds::profile::global_path()),
        path_w_(planner_p_ ? *planner_p_ : p_, path_t_, dds::profile::global_path()),
        threat_t_(p_, dds::profile::threat_report()),
        threat_w_(p_, threat_t_, dds::profile::threat_report(), partition("src", 1)),
        state_t_(p_, dds::profile::vehicle_state()),
        state_w_(p_, state_t_, dds::profile::vehicle_state(), partition("v", vehicle_id)),
        clock_t_(p_, dds::profile::sim_clock()),
        clock_w_(p_, clock_t_, dds::profile::sim_clock()),
        command_t_(p_, dds::profile::velocity_command()),
        command_r_(p_, command_t_, dds::profile::velocity_command(), any()),
        replan_t_(p_, dds::profile::replan_request()),
        replan_r_(p_, replan_t_, dds::profile::replan_request(), any()),
        status_t_(p_, dds::profile::executive_status()),
        status_r_(p_, status_t_, dds::profile::executive_status(), any()),
        command_ws_(p_),
        status_ws_(p_),
        replan_ws_(p_) {
    command_ws_.attach(command_r_.data_condition(), 1);
    status_ws_.attach(status_r_.data_condition(), 1);
    replan_ws_.attach(replan_r_.data_condition(), 1);
  }

  // The streams are volatile: wait until the executive's readers match before writing them.
  void wait_for_executive() {
    REQUIRE(state_w_.wait_for_readers(1, DDS_SECS(10)));
    REQUIRE(clock_w_.wait_for_readers(1, DDS_SECS(10)));
    REQUIRE(command_r_.wait_for_writers(1, DDS_SECS(10)));
  }

  void send_mission(std::uint64_t mission_id, const Scenario& s, std::uint64_t seed = 1) {
    send_mission_edited(mission_id, s, [](hexnav_msg_MissionRequest&) {}, seed);
  }
  // The mission's fields as the ground station fills them, then changed by `edit` (a bad field).
  template <class Edit>
  void send_mission_edited(std::uint64_t mission_id, const Scenario& s, Edit edit, std::uint64_t seed = 1) {
    dds::Sample<hexnav_msg_MissionRequest> r;
    r->vehicle_id = vehicle_id_;
    r->mission_id = mission_id;
    r->seed = seed;
    REQUIRE_FALSE(dds::set_scenario_fields(*r, s));
    edit(*r);
    REQUIRE(mission_w_.write(*r) == DDS_RETCODE_OK);
  }

  void send_path(std::uint64_t mission_id, std::uint32_t plan_id, std::span<const Vec2> nodes,
                 hexnav_msg_PlanStatus status = hexnav_msg_PLAN_OK, const char* reason = "") {
    dds::Sample<hexnav_msg_GlobalPath> g;
    g->vehicle_id = vehicle_id_;
    g->mission_id = mission_id;
    g->plan_id = plan_id;
    g->status = status;
    dds::set_bounded(g->reason, reason);
    dds::set_bounded(g->algorithm, "exact");
    dds::reserve(g->key_nodes_m, static_cast<std::uint32_t>(std::max<std::size_t>(1, nodes.size())));
    g->key_nodes_m._length = static_cast<std::uint32_t>(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) g->key_nodes_m._buffer[i] = {nodes[i].x, nodes[i].y};
    REQUIRE(path_w_.write(*g) == DDS_RETCODE_OK);
    plan_id_ = std::max(plan_id_, plan_id);  // SimClock.plan_id: the latest the simulator saw
  }

  // A ground station's command (volatile: waits for the executive's reader first).
  // The writer is made on first use: the other cases' traffic stays as it was.
  dds::Writer<hexnav_msg_FlightCommand>& flight_writer() {
    if (!flight_t_) {
      flight_t_.emplace(p_, dds::profile::flight_command());
      flight_w_.emplace(p_, *flight_t_, dds::profile::flight_command());
    }
    return *flight_w_;
  }
  void send_flight_command(std::uint64_t seq, hexnav_msg_FlightCommandKind kind, Vec2 goal = {}) {
    dds::Writer<hexnav_msg_FlightCommand>& w = flight_writer();
    REQUIRE(w.wait_for_readers(1, DDS_SECS(10)));
    hexnav_msg_FlightCommand c{};
    c.vehicle_id = vehicle_id_;
    c.seq = seq;
    c.kind = kind;
    c.goal_m = {goal.x, goal.y};
    c.issued_ns = 0;
    REQUIRE(w.write(c) == DDS_RETCODE_OK);
  }
  void send_raw_flight_command(const hexnav_msg_FlightCommand& c) {
    dds::Writer<hexnav_msg_FlightCommand>& w = flight_writer();
    REQUIRE(w.wait_for_readers(1, DDS_SECS(10)));
    REQUIRE(w.write(c) == DDS_RETCODE_OK);
  }

  void send_threat(std::int32_t id, Vec2 center, double radius_m, std::uint32_t source = 1) {
    hexnav_msg_ThreatReport t{};
    t.source_id = source;
    t.threat_id = id;
    dds::set_bounded(t.name, "popup-" + std::to_string(id));
    t.center_m = {center.x, center.y};
    t.radius_m = radius_m;
    t.generation = ++generation_;
    REQUIRE(threat_writer(source).write(t) == DDS_RETCODE_OK);
  }
  // As written, generation included (0: not a report the simulator announces in SimClock).
  void send_raw_threat(const hexnav_msg_ThreatReport& t) { REQUIRE(threat_writer(t.source_id).write(t) == DDS_RETCODE_OK); }
  void dispose_threat(std::int32_t id, std::uint32_t source = 1) {
    hexnav_msg_ThreatReport t{};
    t.source_id = source;
    t.threat_id = id;
    REQUIRE(threat_writer(source).dispose(t) == DDS_RETCODE_OK);
  }

  // Writes a state (seq and stamp as given), as the simulator does before a tick.
  void send_state(std::uint64_t seq, std::int64_t stamp_ns, const VehicleState& s) { send_raw_state(state_msg(vehicle_id_, seq, stamp_ns, s)); }
  // Vehicle `vehicle_id`'s state sample.
  static hexnav_msg_VehicleState state_msg(std::uint32_t vehicle_id, std::uint64_t seq, std::int64_t stamp_ns, const VehicleState& s) {
    hexnav_msg_VehicleState m{};
    m.vehicle_id = vehicle_id;
    m.stamp_ns = stamp_ns;
    m.seq = seq;
    m.x_m = s.position_m.x;
    m.y_m = s.position_m.y;
    m.heading_rad = s.heading_rad;
    m.v_mps = s.v_mps;
    m.omega_radps = s.omega_radps;
    return m;
  }
  void send_raw_state(const hexnav_msg_VehicleState& m) { REQUIRE(state_writer(m.vehicle_id).write(m) == DDS_RETCODE_OK); }
  // Another vehicle's state (a fleet's: the same topic, another instance).
  void send_other_state(std::uint32_t vehicle_id, std::uint64_t seq, std::int64_t stamp_ns, const VehicleState& s) {
    send_raw_state(state_msg(vehicle_id, seq, stamp_ns, s));
  }

  void send_clock(std::uint64_t tick, std::uint64_t mission_id, std::uint64_t state_seq) {
    hexnav_msg_SimClock c{};
    c.vehicle_id = vehicle_id_;
    c.stamp_ns = static_cast<std::int64_t>(tick) * kPeriodNs;
    c.tick = tick;
    c.period_ns = kPeriodNs;
    c.mode = hexnav_msg_CLOCK_MODE_LOCKSTEP;
    c.state = hexnav_msg_SIM_RUNNING;
    c.mission_id = mission_id;
    c.state_seq = state_seq;
    c.threat_generation = generation_;
    c.plan_id = plan_id_;
    c.sky._buffer = sky_.empty() ? nullptr : sky_.data();
    c.sky._length = c.sky._maximum = static_cast<std::uint32_t>(sky_.size());
    c.sky._release = false;
    REQUIRE(clock_w_.write(c) == DDS_RETCODE_OK);
  }
  // A lockstep fleet's other vehicles, carried by every clock from now on (SimClock.sky).
  void set_sky(std::vector<hexnav_msg_SkyVehicle> sky) { sky_ = std::move(sky); }
  static hexnav_msg_SkyVehicle sky_vehicle(std::uint32_t vehicle_id, std::uint64_t seq, std::int64_t stamp_ns, const VehicleState& s) {
    const hexnav_msg_VehicleState m = state_msg(vehicle_id, seq, stamp_ns, s);
    return {m.vehicle_id, m.seq, m.stamp_ns, m.x_m, m.y_m, m.heading_rad, m.v_mps, m.omega_radps};
  }

  // The command answering `tick` (earlier ticks' are skipped, a later one fails the test).
  std::optional<hexnav_msg_VelocityCommand> wait_command(std::uint64_t tick, dds_duration_t timeout = DDS_SECS(10)) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout);
    dds::Sample<hexnav_msg_VelocityCommand> s;
    dds_sample_info_t info;
    for (;;) {
      while (command_r_.take_one(s, info) > 0) {
        if (!info.valid_data || s->vehicle_id != vehicle_id_) continue;
        ++commands_seen_;
        if (s->tick == tick) return *s;
        if (s->tick > tick) {
          FAIL_CHECK("command for tick " << s->tick << " while waiting for " << tick);
          return std::nullopt;
        }
      }
      const auto left = end - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return std::nullopt;
      command_ws_.wait(std::min<dds_duration_t>(DDS_MSECS(50), std::chrono::duration_cast<std::chrono::nanoseconds>(left).count()));
    }
  }
  // The next command of this vehicle, whatever its tick (real-time tests): nullopt when none
  // arrives within the timeout.
  std::optional<hexnav_msg_VelocityCommand> next_command(dds_duration_t timeout = DDS_SECS(10)) {
    std::optional<hexnav_msg_VelocityCommand> found;
    until(command_ws_, std::chrono::nanoseconds(timeout), [&] {
      dds::Sample<hexnav_msg_VelocityCommand> s;
      dds_sample_info_t info;
      while (!found && command_r_.take_one(s, info) > 0) {
        if (!info.valid_data || s->vehicle_id != vehicle_id_) continue;
        ++commands_seen_;
        found = *s;
      }
      return found.has_value();
    });
    return found;
  }
  // Every command waiting now (real-time tests).
  int drain_commands(std::vector<hexnav_msg_VelocityCommand>* into = nullptr) {
    int n = 0;
    command_r_.take_each([&](const hexnav_msg_VelocityCommand& c, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      ++n;
      if (into) into->push_back(c);
    });
    commands_seen_ += static_cast<std::uint64_t>(n);
    return n;
  }

  // The newest ExecutiveStatus of this vehicle once pred holds for it.
  std::optional<hexnav_msg_ExecutiveStatus> wait_status(const std::function<bool(const hexnav_msg_ExecutiveStatus&)>& pred,
                                                        std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
    std::optional<hexnav_msg_ExecutiveStatus> found;
    until(status_ws_, timeout, [&] {
      status_r_.take_each([&](const hexnav_msg_ExecutiveStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data || s.vehicle_id != vehicle_id_) return;
        last_status_ = s;
        if (pred(s)) found = s;
      });
      return found.has_value();
    });
    return found;
  }
  const std::optional<hexnav_msg_ExecutiveStatus>& last_status() const { return last_status_; }

  std::optional<hexnav_msg_ReplanRequest> wait_replan(std::uint32_t request_id, std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
    std::optional<hexnav_msg_ReplanRequest> found;
    until(replan_ws_, timeout, [&] {
      replan_r_.take_latest();
      if (replan_r_.has_latest() && replan_r_.latest().request_id == request_id) {
        found = replan_r_.latest();  // the Disk buffer stays the reader's: copy what tests need
        avoid_.assign(replan_r_.latest().avoid._buffer, replan_r_.latest().avoid._buffer + replan_r_.latest().avoid._length);
      }
      return found.has_value();
    });
    return found;
  }
  const std::vector<hexnav_msg_Disk>& last_avoid() const { return avoid_; }

  std::uint64_t generation() const { return generation_; }
  std::uint32_t plan_id() const { return plan_id_; }
  void set_plan_id(std::uint32_t p) { plan_id_ = p; }
  std::uint64_t commands_seen() const { return commands_seen_; }
  dds::Participant& participant() { return p_; }

 private:
  static dds::Participant make_participant(dds_domainid_t domain, const dds::Credentials* c, bool secured) {
    if (secured) return dds::Participant(domain, c);
    return dds::Participant(domain);
  }
  std::string partition(const char* prefix, std::uint32_t id) const { return secured_ ? prefix + std::to_string(id) : std::string(); }
  std::string any() const { return secured_ ? std::string("*") : std::string(); }
 public:
  // A state as written, by the writer of vehicle `partition_of`'s partition (secured: v<N>):
  // another vehicle's key speaking for this one.
  void send_state_from(std::uint32_t partition_of, const hexnav_msg_VehicleState& m) {
    REQUIRE(state_writer(partition_of).write(m) == DDS_RETCODE_OK);
  }

 private:
  // Plain, one writer for every vehicle and source; secured, one per partition (made on first use).
  dds::Writer<hexnav_msg_VehicleState>& state_writer(std::uint32_t vehicle_id) {
    if (!secured_ || vehicle_id == vehicle_id_) return state_w_;
    auto& w = other_state_w_[vehicle_id];
    if (!w) w = std::make_unique<dds::Writer<hexnav_msg_VehicleState>>(p_, state_t_, dds::profile::vehicle_state(), partition("v", vehicle_id));
    return *w;
  }
  dds::Writer<hexnav_msg_ThreatReport>& threat_writer(std::uint32_t source) {
    if (!secured_ || source == 1) return threat_w_;
    auto& w = other_threat_w_[source];
    if (!w) w = std::make_unique<dds::Writer<hexnav_msg_ThreatReport>>(p_, threat_t_, dds::profile::threat_report(), partition("src", source));
    return *w;
  }

  // Runs `done` (which takes from a reader) until it returns true, waiting on the reader's data
  // condition in between; false when the deadline passes first.
  template <class Done>
  static bool until(dds::WaitSet& ws, std::chrono::nanoseconds timeout, Done done) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (done()) return true;
      const auto left = end - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return false;
      ws.wait(std::min<dds_duration_t>(DDS_MSECS(100), left.count()));
    }
  }

  std::uint32_t vehicle_id_;
  bool secured_;
  dds::Participant p_;
  std::unique_ptr<dds::Participant> planner_p_;  // secured: the mission planner's role, for the paths
  dds::Topic<hexnav_msg_MissionRequest> mission_t_;
  dds::Writer<hexnav_msg_MissionRequest> mission_w_;
  dds::Topic<hexnav_msg_GlobalPath> path_t_;
  dds::Writer<hexnav_msg_GlobalPath> path_w_;
  dds::Topic<hexnav_msg_ThreatReport> threat_t_;
  dds::Writer<hexnav_msg_ThreatReport> threat_w_;
  dds::Topic<hexnav_msg_VehicleState> state_t_;
  dds::Writer<hexnav_msg_VehicleState> state_w_;
  dds::Topic<hexnav_msg_SimClock> clock_t_;
  dds::Writer<hexnav_msg_SimClock> clock_w_;
  dds::Topic<hexnav_msg_VelocityCommand> command_t_;
  dds::Reader<hexnav_msg_VelocityCommand> command_r_;
  dds::Topic<hexnav_msg_ReplanRequest> replan_t_;
  dds::Reader<hexnav_msg_ReplanRequest> replan_r_;
  dds::Topic<hexnav_msg_ExecutiveStatus> status_t_;
  dds::Reader<hexnav_msg_ExecutiveStatus> status_r_;
  std::map<std::uint32_t, std::unique_ptr<dds::Writer<hexnav_msg_VehicleState>>> other_state_w_;
  std::map<std::uint32_t, std::unique_ptr<dds::Writer<hexnav_msg_ThreatReport>>> other_threat_w_;
  std::optional<dds::Topic<hexnav_msg_FlightCommand>> flight_t_;
  std::optional<dds::Writer<hexnav_msg_FlightCommand>> flight_w_;
  dds::WaitSet command_ws_;
  dds::WaitSet status_ws_;
  dds::WaitSet replan_ws_;
  std::uint64_t generation_ = 0;
  std::uint32_t plan_id_ = 0;
  std::vector<hexnav_msg_SkyVehicle> sky_;
  std::uint64_t commands_seen_ = 0;
  std::optional<hexnav_msg_ExecutiveStatus> last_status_;
  std::vector<hexnav_msg_Disk> avoid_;
};

}  // namespace hexnav::executive::test
