#include "hexnav/executive/adapter/input_stage.hpp"

#include <algorithm>
#include <cstring>
#include <ctime>

namespace hexnav::executive::adapter {

namespace {
std::uint64_t realtime_us() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ULL + static_cast<std::uint64_t>(ts.tv_nsec) / 1000ULL;
}
}  // namespace

InputStage::InputStage(std::uint32_t vehicle_id, bool stamp_by_arrival, std::uint32_t path_cells_capacity, MissionChannel& channel,
                       EventRing& events, ExecutiveRun& run)
    : vehicle_id_(vehicle_id), by_arrival_(stamp_by_arrival), channel_(channel), events_(events), run_(run) {
  run_.set_per_source(threat_limits_.per_source);  // the default quota until set_threat_limits()
  // Room once for the longest path taken without allocating (docs/dds.md#allocation).
  const auto key_nodes = static_cast<std::uint32_t>(ExecutiveConfig{}.max_key_nodes);
  for (dds::Sample<hexnav_msg_GlobalPath>* s : {&path_in_, &path_parked_}) {
    dds::reserve((*s)->key_nodes_m, key_nodes);
    dds::reserve((*s)->key_node_cells, key_nodes);
    dds::reserve((*s)->cells, path_cells_capacity);
  }
}

// The current mission is the stage's; one still in the mailbox is the mailbox's.
InputStage::~InputStage() { delete current_; }

void InputStage::poll(InputReaders& r) noexcept {
  swap_in_mission();
  take_rejection_note();
  dds_sample_info_t info;
  while (r.path.take_one(path_in_, info) > 0) offer_path(info.valid_data);
  const dds::WriterPartitions* threat_writers = check_writers_ ? r.threat_writers : nullptr;
  r.threat.take_each([this, threat_writers](const hexnav_msg_ThreatReport& m, const dds_sample_info_t& i) {
    if (threat_writers != nullptr && !writer_speaks_for(*threat_writers, i, "threat_report", dds::WriterPartitions::Prefix::source, m.source_id)) {
      ++taken_.threats;
      ++counters_.rejected_threats;
      set_error(last_threat_error_, scratch_error_);
      return;
    }
    offer_threat(m, i);
  });
  end_threats();
  // Secured, this vehicle's own states have a reader of their own (own_state): the fleet's
  // reader then skips them (the same samples, taken there).
  const bool own_apart = r.own_state != nullptr;
  const auto take_states = [this](auto& reader, const dds::WriterPartitions* writers, bool skip_own) {
    reader.take_each([this, writers, skip_own](const hexnav_msg_VehicleState& m, const dds_sample_info_t& i) {
      if (writers != nullptr && !writer_speaks_for(*writers, i, "vehicle_state", dds::WriterPartitions::Prefix::vehicle, m.vehicle_id)) {
        ++counters_.rejected_states;
        set_error(last_state_error_, scratch_error_);
        return;
      }
      if (skip_own && m.vehicle_id == vehicle_id_) return;
      // Lockstep: the others come in the clock (set_sky); another vehicle's sample here (one in
      // the default partition, or keyed another vehicle in this one's) is not used.
      if (!by_arrival_ && m.vehicle_id != vehicle_id_) {
        ++taken_.states;
        return;
      }
      offer_state(m, i);
    });
  };
  if (own_apart) take_states(*r.own_state, check_writers_ ? r.own_state_writers : nullptr, false);
  take_states(r.state, check_writers_ ? r.state_writers : nullptr, own_apart);
  // Commands are rare: look at the reader's condition before taking (no take on an empty reader).
  if (r.command != nullptr && dds_triggered(r.command->data_condition()) > 0) {
    r.command->take_each([this](const hexnav_msg_FlightCommand& m, const dds_sample_info_t& i) { offer_command(m, i.valid_data); });
  }
}

LoopEvent InputStage::event(LoopEvent::Kind kind) const noexcept {
  LoopEvent e;
  e.kind = kind;
  e.tick = tick_;
  e.t_s = now_s_;
  return e;
}

void InputStage::set_error(ErrorText& kind_error, const ErrorText& text) noexcept {
  kind_error = text;
  last_error_ = text;
}


SeenInputs InputStage::seen() const noexcept {
  SeenInputs s;
  s.state_seq = seen_state_seq_;
  s.threat_generation = max_generation_;
  s.has_mission = current_ != nullptr;
  s.mission_id = current_ != nullptr ? current_->mission_id : 0;
  s.plan_id = seen_plan_id_;
  for (int i = 0; i < other_count_ && i < kMaxSky; ++i) {
    const OtherSlot& o = other_slots_[static_cast<std::size_t>(i)];
    s.others[static_cast<std::size_t>(i)] = {o.id, o.seq};
    s.others_count = i + 1;
  }
  return s;
}

ServiceCounters InputStage::counters() const noexcept {
  ServiceCounters c = counters_;
  c.rejected_missions = channel_.rejected.load(std::memory_order_relaxed);
  // The run's, over every mission flown: the executive core keeps them (ExecutiveRun::counters()).
  const RunCounters run = run_.counters();
  c.stale_ticks = run.executive.stale_ticks;
  c.fallbacks = run.idwa.fallbacks;
  c.replan_retries = run.executive.replan_retries;
  c.replans_unanswered = run.executive.replans_unanswered;
  return c;
}

std::uint32_t InputStage::outstanding_request() const noexcept {
  if (current_ == nullptr) return 0;
  const std::uint32_t id = current_->exec->replan_request().id;
  // The answer to request k is plan 1 + k.
  return id > 0 && 1 + id > last_plan_id_ ? id : 0;
}

// ---- missions -------------------------------------------------------------------------------------

void InputStage::swap_in_mission() noexcept {
  Mission* fresh = channel_.missions.take();
  if (fresh == nullptr) return;
  Mission* old = current_;
  // The run's counters go on, and the threats known now (reported before any mission, or during
  // the one before) are the new Executive's: the run lends it its one table.
  run_.begin(*fresh->exec);
  current_ = fresh;
  ++mission_serial_;
  channel_.missions.give_back(old);  // freed by the supervisor
  period_ns_ = fresh->period_ns;
  period_s_ = fresh->config.idwa.control_period_s;
  limits_ = fresh->limits;
  state_timeout_s_ = fresh->config.state_timeout_s;
  // A new mission starts its own numbering (docs/dds.md#identity-and-numbering).
  state_seq_ = 0;
  seen_state_seq_ = 0;
  max_generation_ = 0;
  last_plan_id_ = 0;
  flown_plan_id_ = 0;
  seen_plan_id_ = 0;
  LoopEvent e = event(LoopEvent::Kind::mission_started);
  e.tick = 0;
  e.a = fresh->mission_id;
  events_.emit(e);
  // Its path may have come first.
  if (parked_ && path_parked_->mission_id == fresh->mission_id) {
    parked_ = false;
    seen_plan_id_ = path_parked_->plan_id;
    apply_path(*path_parked_);
  }
}

void InputStage::take_rejection_note() noexcept {
  ErrorNote* note = channel_.rejections.take();
  if (note == nullptr) return;
  last_error_ = note->text;
  channel_.rejections.give_back(note);
}

// ---- paths ------------------------------------------------------------------------------------------

void InputStage::offer_path(bool valid_data) noexcept {
  ++taken_.paths;
  if (!valid_data) return;
  const hexnav_msg_GlobalPath& m = *path_in_;
  if (m.vehicle_id != vehicle_id_) return;
  if (current_ != nullptr && m.mission_id == current_->mission_id) {
    seen_plan_id_ = std::max(seen_plan_id_, m.plan_id);
    apply_path(m);
  } else {
    // Another mission's path (or none flies yet): keep the newest until its mission comes.
    path_parked_.swap(path_in_);
    parked_ = true;
  }
}

void InputStage::apply_path(const hexnav_msg_GlobalPath& m) noexcept {
  PathContext ctx;
  ctx.vehicle_id = vehicle_id_;
  ctx.mission_id = current_->mission_id;
  ctx.last_plan_id = last_plan_id_;
  ctx.outstanding_request_id = outstanding_request();
  ctx.max_key_nodes = current_->config.max_key_nodes;
  const PathResult res = check_path(m, ctx);
  Executive& ex = *current_->exec;
  LoopEvent e = event(LoopEvent::Kind::path_flown);
  e.a = m.plan_id;
  switch (res.action) {
    case PathAction::fly: {
      const std::span<const Vec2> nodes = key_nodes(m, current_->key_nodes);
      if (const Result<void, StaticError> set = ex.set_path(nodes); !set.ok()) {
        ++counters_.rejected_paths;
        BadField r;
        r.field = "key_nodes_m";
        r.what = set.error().what;
        describe_rejection(scratch_error_, m, r);
        set_error(last_path_error_, scratch_error_);
        return;
      }
      last_plan_id_ = flown_plan_id_ = m.plan_id;
      // A restarted executive numbers its requests above the plan it flies.
      ex.continue_numbering(m.plan_id);
      e.b = nodes.size();
      events_.emit(e);
      return;
    }
    case PathAction::unavailable:
      ex.path_unavailable();
      last_plan_id_ = m.plan_id;
      e.kind = LoopEvent::Kind::path_unavailable;
      e.text.add(m.reason);
      events_.emit(e);
      return;
    case PathAction::no_plan:
      last_plan_id_ = m.plan_id;
      e.kind = LoopEvent::Kind::no_plan;
      e.text.add(m.reason);
      events_.emit(e);
      return;
    case PathAction::other_mission:
    case PathAction::ignored:
      return;
    case PathAction::rejected:
      ++counters_.rejected_paths;
      describe_rejection(scratch_error_, m, res.why);
      set_error(last_path_error_, scratch_error_);
      return;
  }
}

// Whether the sample's writer is in partition <prefix><id>; when not, the reason in scratch_error_.
// The table is read only (filled as writers match, off the loop; a writer-gone notice passes,
// WriterPartitions::check).
bool InputStage::writer_speaks_for(const dds::WriterPartitions& w, const dds_sample_info_t& info, const char* topic,
                                   dds::WriterPartitions::Prefix prefix, std::uint32_t id) noexcept {
  const dds::WriterPartitions::Verdict v = w.check(info, prefix, id);
  if (v == dds::WriterPartitions::Verdict::in) return true;
  const char* p = prefix == dds::WriterPartitions::Prefix::vehicle ? "v" : "src";
  scratch_error_.clear();
  if (v == dds::WriterPartitions::Verdict::unknown) {
    ++unresolved_;
    scratch_error_.add(topic).add(" (").add(p).add_uint(id).add("): its writer is not resolved (its partitions not known: look-up failed or ")
        .add("more than 64 writers); rejected");
    return false;
  }
  ++forged_;
  scratch_error_.add(topic).add(" (").add(p).add_uint(id).add("): its writer is not in partition ").add(p).add_uint(id)
      .add(": its permissions do not let it speak for ").add(p).add_uint(id).add(" (forged, rejected)");
  return false;
}

// ---- threats ----------------------------------------------------------------------------------------

void InputStage::offer_threat(const hexnav_msg_ThreatReport& m, const dds_sample_info_t& info) noexcept {
  ++taken_.threats;
  if (info.valid_data) max_generation_ = std::max(max_generation_, m.generation);
  const ThreatResult res = check_threat(m, info, threat_limits_);
  if (res.action == ThreatAction::keep) return;
  if (res.action == ThreatAction::rejected) {
    ++counters_.rejected_threats;
    describe_rejection(scratch_error_, m, res.why);
    set_error(last_threat_error_, scratch_error_);
    return;
  }
  if (batch_.full()) end_threats();
  ThreatChange c;
  c.withdraw = res.action == ThreatAction::withdraw;
  c.source = m.source_id;
  c.id = m.threat_id;
  c.center_m = {m.center_m.x_m, m.center_m.y_m};
  c.radius_m = m.radius_m;
  // Withdrawals after every report of the batch: an instance's state is its latest.
  c.generation = c.withdraw ? ~0ULL : m.generation;
  batch_.add(c);
}

void InputStage::end_threats() noexcept {
  batch_.drain([this](const ThreatChange& c) { apply_threat(c); });
  // Those the full table refused, as soon as there is room (in the order they came).
  if (pending_.size() > 0 && !run_.threats().full()) {
    pending_.take_while([this](const ThreatChange& c) { return to_run(c) != ThreatApplied::full; });
  }
}

void InputStage::refuse_threat(std::uint32_t source, std::int32_t id, const char* why) noexcept {
  ++counters_.rejected_threats;
  scratch_error_.clear();
  scratch_error_.add("threat_report(source ").add_uint(source).add(", threat ").add_int(id).add(").threat_id: ").add(why);
  set_error(last_threat_error_, scratch_error_);
}

ThreatApplied InputStage::to_run(const ThreatChange& c) noexcept {
  if (c.withdraw) return run_.withdraw(c.source, c.id);
  const ThreatApplied a = run_.report(c.source, c.id, c.center_m, c.radius_m);
  if (a == ThreatApplied::source_full) refuse_threat(c.source, c.id, "its source has --threat-per-source threats known already");
  if (a == ThreatApplied::invalid) refuse_threat(c.source, c.id, "the executive refused it");
  return a;
}

void InputStage::apply_threat(const ThreatChange& c) noexcept {
  // A pending threat's withdrawal removes it; its new report replaces it (added if there is room now).
  if (pending_.remove(c.source, c.id) && c.withdraw) return;
  switch (to_run(c)) {
    case ThreatApplied::withdrawn:
    case ThreatApplied::not_known:
    case ThreatApplied::source_full:
    case ThreatApplied::invalid:
      return;
    case ThreatApplied::full:
      // Never dropped: kept until there is room, and the vehicle holds meanwhile.
      if (!pending_.put(c)) return refuse_threat(c.source, c.id, "more than 128 threats at once: lost, the vehicle holds until restarted");
      scratch_error_.clear();
      scratch_error_.add("threat_report(source ").add_uint(c.source).add(", threat ").add_int(c.id).add(").threat_id: ");
      scratch_error_.add("more than 64 threats known at once: kept pending, the vehicle holds until there is room");
      set_error(last_threat_error_, scratch_error_);
      return;
    case ThreatApplied::added:
    case ThreatApplied::moved:
      return;
  }
}

// ---- ground-station commands ----------------------------------------------------------------------

void InputStage::offer_command(const hexnav_msg_FlightCommand& m, bool valid_data) noexcept {
  ++taken_.commands;
  if (!valid_data) return;
  CommandSeqRule rule;
  rule.last_seq = command_seq_;
  rule.wall_us = wall_us_ != 0 ? wall_us_ : realtime_us();
  rule.window = command_seq_window_;
  const FlightCommandResult res = check_flight_command(m, vehicle_id_, rule);
  if (res.verdict == Verdict::ignored) return;
  ack_.seq = m.seq;
  ack_.reason.clear();
  const char* why = nullptr;
  if (res.verdict == Verdict::rejected) {
    describe_rejection(scratch_error_, m, res.why);
  } else if (current_ == nullptr) {
    why = "no mission";
  } else if (const Result<void, StaticError> taken = current_->exec->command(res.kind, res.goal_m); !taken.ok()) {
    why = taken.error().what;
  }
  if (why != nullptr) {
    BadField b;
    const bool goal = std::strncmp(why, "goal_m ", 7) == 0;
    b.field = goal ? "goal_m" : "kind";
    b.what = goal ? why + 7 : why;
    describe_rejection(scratch_error_, m, b);
  }
  ack_.accepted = res.verdict == Verdict::accepted && why == nullptr;
  // Only a command taken moves the mark, and only from inside the window (an ABORT outside it
  // is taken but moves nothing): no command, rejected or not, can make later ones stale.
  if (ack_.accepted && res.in_window) command_seq_ = m.seq;
  LoopEvent e = event(LoopEvent::Kind::flight_command);
  e.a = m.seq;
  e.b = ack_.accepted ? 1 : 0;
  if (ack_.accepted) {
    ++counters_.commands_accepted;
    e.text.add(to_string(res.kind));
  } else {
    ++counters_.commands_rejected;
    ack_.reason.add(scratch_error_.c_str());
    e.text.add(scratch_error_.c_str());
    last_error_ = scratch_error_;
  }
  events_.emit(e);
}

}  // namespace hexnav::executive::adapter
