// The input stage's vehicle states (input_stage.hpp: offer_state, others): this vehicle's own
// and the fleet's other vehicles'. The other steps of poll() are input_stage.cpp.
#include <algorithm>
#include <climits>
#include <cstring>

#include "hexnav/executive/adapter/input_stage.hpp"

namespace hexnav::executive::adapter {

namespace {
// Field for field (the struct has padding): the same sample.
bool same_state(const hexnav_msg_VehicleState& a, const hexnav_msg_VehicleState& b) noexcept {
  return a.vehicle_id == b.vehicle_id && a.stamp_ns == b.stamp_ns && a.seq == b.seq && a.x_m == b.x_m && a.y_m == b.y_m &&
         a.heading_rad == b.heading_rad && a.v_mps == b.v_mps && a.omega_radps == b.omega_radps;
}
}  // namespace

// ---- states -----------------------------------------------------------------------------------------

void InputStage::offer_state(const hexnav_msg_VehicleState& m, const dds_sample_info_t& info) noexcept {
  ++taken_.states;
  if (m.vehicle_id != vehicle_id_) return offer_other(m, info);
  if (!info.valid_data) return;
  seen_state_seq_ = std::max(seen_state_seq_, m.seq);
  // The accepted state again, unchanged (lockstep's hand-over sends a tick again): no news.
  if (has_state_ && m.seq == state_seq_ && same_state(m, accepted_msg_)) {
    ++taken_.repeats;
    return;
  }
  VehicleState s;
  StateResult res = to_core(m, vehicle_id_, state_seq_, limits_, s);
  if (res.verdict == Verdict::rejected && std::strcmp(res.why.field, "seq") == 0 && restart_.stale(m.seq)) {
    // A restarted numbering (seq_restart.hpp): this one is the new stream's first.
    LoopEvent e = event(LoopEvent::Kind::seq_restarted);
    e.a = state_seq_;
    e.b = m.seq;
    events_.emit(e);
    res = to_core(m, vehicle_id_, 0, limits_, s);
  }
  if (res.verdict == Verdict::rejected) {
    ++counters_.rejected_states;
    describe_rejection(scratch_error_, m, res.why);
    set_error(last_state_error_, scratch_error_);
    return;
  }
  if (res.verdict != Verdict::accepted) return;
  restart_.accepted();
  state_ = s;
  has_state_ = true;
  state_seq_ = m.seq;
  accepted_msg_ = m;
  // Real time: stamped by arrival on the executive's clock (hosts' clocks are not
  // synchronised). Lockstep: the simulator's mission time, on the tick grid.
  state_stamp_s_ = by_arrival_ ? now_s_ : mission_time_s(m.stamp_ns, period_ns_, period_s_);
}

void InputStage::offer_other(const hexnav_msg_VehicleState& m, const dds_sample_info_t& info) noexcept {
  int slot = -1;
  for (int i = 0; i < other_count_; ++i) {
    if (other_slots_[static_cast<std::size_t>(i)].id == m.vehicle_id) slot = i;
  }
  if (info.instance_state != DDS_IST_ALIVE) {
    // Disposed (it landed), unregistered or its writer gone: no longer in the sky. A sample
    // that came with the notice is older than the notice.
    if (slot < 0) return;
    other_slots_[static_cast<std::size_t>(slot)] = other_slots_[static_cast<std::size_t>(other_count_ - 1)];
    --other_count_;
    return;
  }
  if (!info.valid_data) return;
  VehicleState s;
  const std::uint64_t last = slot >= 0 ? other_slots_[static_cast<std::size_t>(slot)].seq : 0;
  StateResult res = to_core(m, m.vehicle_id, last, limits_, s);
  if (res.verdict == Verdict::rejected && std::strcmp(res.why.field, "seq") == 0) {
    // Another vehicle's numbering restarts with its simulator or autopilot: a lower seq is that
    // vehicle's newest state (this vehicle's own stream has the careful detector above; for
    // the others' disks the newest sample is the best guess).
    if (m.seq == last) return;  // a duplicate
    res = to_core(m, m.vehicle_id, 0, limits_, s);
  }
  if (res.verdict == Verdict::rejected) {
    ++counters_.rejected_states;
    describe_rejection(scratch_error_, m, res.why);
    set_error(last_state_error_, scratch_error_);
    return;
  }
  if (res.verdict != Verdict::accepted) return;
  if (slot < 0) {
    if (other_count_ >= kMaxOthers || m.vehicle_id > static_cast<std::uint32_t>(INT32_MAX)) {
      ++counters_.rejected_states;
      BadField b;
      b.field = "vehicle_id";
      b.what = other_count_ >= kMaxOthers ? "more than 31 other vehicles heard of at once" : "above 2^31 - 1: not a fleet's vehicle id";
      describe_rejection(scratch_error_, m, b);
      set_error(last_state_error_, scratch_error_);
      return;
    }
    slot = other_count_++;
  }
  OtherSlot& o = other_slots_[static_cast<std::size_t>(slot)];
  o.id = m.vehicle_id;
  o.seq = m.seq;
  o.v.id = static_cast<std::int32_t>(m.vehicle_id);
  o.v.state = s;
  // Real time: by arrival on this executive's clock. Lockstep: the others' states of tick k come
  // in its clock (SimClock.sky, set_sky; docs/hil-sim.md#fleets), so a state taken since the
  // last step is of the tick about to be stepped: it is stamped with that tick's time when it is
  // used (others()).
  o.v.stamp_s = now_s_;
  o.fresh = !by_arrival_;
}

void InputStage::set_sky(const ClockTick& c) noexcept {
  sky_ = c.sky;
  sky_count_ = std::clamp(c.sky_count, 0, kMaxSky);
  sky_set_ = true;
  dds_sample_info_t info{};
  info.valid_data = true;
  info.instance_state = DDS_IST_ALIVE;
  for (int i = 0; i < sky_count_; ++i) {
    const SkyState& v = sky_[static_cast<std::size_t>(i)];
    if (v.seq == 0 || v.vehicle_id == vehicle_id_) continue;  // withheld; never this vehicle's own
    hexnav_msg_VehicleState m{};
    m.vehicle_id = v.vehicle_id;
    m.stamp_ns = v.stamp_ns;
    m.seq = v.seq;
    m.x_m = v.x_m;
    m.y_m = v.y_m;
    m.heading_rad = v.heading_rad;
    m.v_mps = v.v_mps;
    m.omega_radps = v.omega_radps;
    offer_other(m, info);
  }
}

std::span<const OtherVehicle> InputStage::others(double now_s) noexcept {
  std::size_t n = 0;
  for (int i = 0; i < other_count_; ++i) {
    OtherSlot& o = other_slots_[static_cast<std::size_t>(i)];
    if (o.fresh) {
      o.v.stamp_s = now_s;
      o.fresh = false;
    }
    if (now_s - o.v.stamp_s > state_timeout_s_) continue;
    if (sky_set_) {
      bool listed = false;
      for (int j = 0; j < sky_count_; ++j) listed = listed || sky_[static_cast<std::size_t>(j)].vehicle_id == o.id;
      if (!listed) continue;
    }
    // In vehicle id order (insertion; at most 31), whatever order DDS delivered them in: the
    // order hexnav fly gives them in for a fleet whose ids ascend in the scenario.
    std::size_t j = n++;
    for (; j > 0 && others_out_[j - 1].id > o.v.id; --j) others_out_[j] = others_out_[j - 1];
    others_out_[j] = o.v;
  }
  return {others_out_.data(), n};
}

}  // namespace hexnav::executive::adapter
