#include "hexnav/hil/vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "hexnav/executive/wire/modes.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;

std::optional<Command> command_of(const hexnav_msg_VelocityCommand& m) {
  const auto mode = executive::adapter::from_msg(m.mode);
  const auto reason = executive::adapter::from_msg(m.reason);
  if (!mode || !reason) return std::nullopt;
  Command c;
  c.seq = m.seq;
  c.state_seq = m.state_seq;
  c.tick = m.tick;
  c.rates = {m.v_mps, m.omega_radps};
  c.mode = *mode;
  c.reason = *reason;
  c.subpath = m.subpath;
  c.plan_id = m.plan_id;
  c.replan_request_id = m.replan_request_id;
  c.fallback = m.fallback;
  c.cycle_us = m.cycle_us;
  return c;
}

VehicleLimits true_limits_or_believed(const Scenario& s, const VehicleLimits& believed) {
  const Result<VehicleLimits> truth = true_vehicle_limits(s, believed);
  return truth ? *truth : believed;
}

Vehicle::Vehicle(const SimTopics& t, const SimOptions& o, const VehicleLimits& limits)
    : Vehicle(t, o, limits, StateReaders::everyone) {}

Vehicle::Vehicle(const SimTopics& t, const SimOptions& o, const VehicleLimits& limits, StateReaders readers)
    : o_(o),
      // Real time: the deadline the executive's writer offers must not exceed this (RxO).
      // Lockstep: best effort (the hand-over sends a lost tick again, docs/dds.md#lockstep).
      commands_(t.participant, t.command,
                o.mode == ClockMode::realtime
                    ? profile::velocity_command(o.deadline_qos ? profile::command_deadline(o.command_deadline_s, o.speed) : DDS_INFINITY)
                    : profile::lockstep_reader(profile::velocity_command()),
                // secured: only vehicle N's partition v<N> (the executive's that may command it)
                vehicle_partition(o.vehicle_id)),
      // A lockstep fleet's: best effort (a reliable writer whose only reader is best effort was
      // seen to heartbeat at every tick on the built-in config's 0.5 ms interval: 17 packets a
      // tick for 4 vehicles, docs/dds.md#lockstep).
      states_(t.participant, t.state,
              readers == StateReaders::own_executive ? Qos(profile::vehicle_state()).best_effort() : profile::vehicle_state(),
              readers == StateReaders::own_executive ? fleet_state_partition(o.vehicle_id) : vehicle_partition(o.vehicle_id)),
      model_(limits) {
  if (o.ros2_names) ros2_states_.enable(t.participant, profile::vehicle_state());
}

bool Vehicle::deadline_missed() {
  dds_requested_deadline_missed_status_t st{};
  return dds_get_requested_deadline_missed_status(commands_.handle(), &st) == DDS_RETCODE_OK && st.total_count_change > 0;
}

void Vehicle::attach(WaitSet& ws) const { ws.attach(commands_.data_condition(), 3); }

void Vehicle::expect_tick(long k) {
  awaiting_tick_ = k;
  tick_command_.reset();
}

void Vehicle::take() {
  commands_.take_each([&](const hexnav_msg_VelocityCommand& m, const dds_sample_info_t& info) {
    if (!info.valid_data || m.vehicle_id != o_.vehicle_id) return;
    const std::optional<Command> c = command_of(m);
    if (!c) {
      ++ignored_;
      return;
    }
    if (o_.mode == ClockMode::lockstep) {
      if (awaiting_tick_ >= 0 && c->tick == static_cast<std::uint64_t>(awaiting_tick_)) {
        if (tick_command_) {
          ++duplicates_;  // this tick's answer sent again: the first one stands
        } else {
          tick_command_ = c;
          kept_seq_ = c->seq;
        }
      } else if (kept_seq_ != 0 && c->seq == kept_seq_) {
        ++duplicates_;  // the last tick's answer sent again: never this tick's
      } else if (awaiting_tick_ >= 0) {
        ++ignored_;  // a late answer to a tick that timed out
      }
    } else {
      newest_ = c;  // samples come in the executive's order: the last is the newest
    }
  });
}

void Vehicle::land() {
  hexnav_msg_VehicleState key{};
  key.vehicle_id = o_.vehicle_id;
  states_.dispose(key);
}

std::uint64_t Vehicle::publish_state(double t) {
  state_written_ = false;
  if (o_.withholds(t)) {
    ++withheld_;
    return 0;
  }
  const VehicleState& s = model_.state();
  hexnav_msg_VehicleState m{};
  m.vehicle_id = o_.vehicle_id;
  m.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  m.seq = ++state_seq_;
  m.x_m = s.position_m.x;
  m.y_m = s.position_m.y;
  m.heading_rad = s.heading_rad;
  m.v_mps = s.v_mps;
  m.omega_radps = s.omega_radps;
  states_.write(m);
  ros2_states_.write(m);
  last_state_ = m;
  state_written_ = true;
  return m.seq;
}

void Vehicle::resend_state() {
  if (state_written_) states_.write(last_state_);
}

}  // namespace hexnav::hil
