#pragma once

// The loop's input stage (docs/executive.md#the-tick-body, steps 1-4): everything the executive
// takes in before it steps. At a tick boundary it swaps in a mission the supervisor posted; it
// takes every waiting GlobalPath, ThreatReport and VehicleState, checks each with the adapter's
// rules (conversions.hpp), applies paths and threats to the current Executive and keeps the
// newest accepted state; it counts what it rejects and keeps the reason (last_error). Threats go
// into the core's ExecutiveRun (the service's: the one threat table across missions, the
// Executive flying now), in which this stage begins each swapped-in mission's Executive. It parks
// a path that came before its mission and detects a restarted state numbering. It keeps the other
// vehicles' latest states too (the same topic's other instances: a fleet,
// docs/executive.md#fleets), checked by the same rule, for the core's ExecutiveInputs::others. Loop thread only: nothing here allocates, blocks or throws.
//
// poll(readers) takes from the DDS readers; the offer_*() calls below are the same steps for one
// sample each, which poll() is made of (tests drive the stage through them, without a domain).

#include <array>
#include <cstdint>
#include <span>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/loop_events.hpp"
#include "hexnav/executive/adapter/mission.hpp"
#include "hexnav/executive/adapter/pacer.hpp"
#include "hexnav/executive/adapter/seq_restart.hpp"
#include "hexnav/executive/adapter/telemetry.hpp"
#include "hexnav/executive/adapter/threat_changes.hpp"
#include "hexnav/executive/executive_run.hpp"

namespace hexnav::executive::adapter {

struct InputReaders {
  dds::Reader<hexnav_msg_GlobalPath>& path;
  dds::Reader<hexnav_msg_ThreatReport>& threat;
  dds::Reader<hexnav_msg_VehicleState>& state;
  dds::Reader<hexnav_msg_FlightCommand>* command = nullptr;  // ground-station commands (none: not read)
  // Secured: the tables the state and threat readers resolve their writers into as they match
  // (dds::WriterPartitions, off the loop); poll() only reads them. None: not checked.
  const dds::WriterPartitions* state_writers = nullptr;
  const dds::WriterPartitions* threat_writers = nullptr;
  // Secured: this vehicle's states from a reader in its own partition v<N> (none: `state` has
  // them); `state` then gives the other vehicles' only, and this vehicle's forged ones counted.
  dds::Reader<hexnav_msg_VehicleState>* own_state = nullptr;
  const dds::WriterPartitions* own_state_writers = nullptr;
};

class InputStage {
 public:
  // stamp_by_arrival: real time (a state is stamped with the tick's now_s: hosts' clocks are not
  // synchronised); false: lockstep (the simulator's stamp, on the tick grid).
  // path_cells_capacity: GlobalPath.cells room reserved in the path buffers (a longer path still
  // arrives, but its buffer grows once, allocating in the loop).
  // run: the executive's state across missions (its threat table's capacity at most kMaxThreats,
  // every mission's popup_capacity); outlives the stage.
  InputStage(std::uint32_t vehicle_id, bool stamp_by_arrival, std::uint32_t path_cells_capacity, MissionChannel& channel,
             EventRing& events, ExecutiveRun& run);
  ~InputStage();
  InputStage(const InputStage&) = delete;
  InputStage& operator=(const InputStage&) = delete;

  // Lockstep: the other vehicles in the sky for the tick about to be stepped, as its SimClock
  // names them, with their states of the tick (each checked as a VehicleState sample is:
  // offer_other); others() gives exactly those from now on (never called in real time).
  void set_sky(const ClockTick& c) noexcept;
  // The clock of the tick in progress (stamps states by arrival and the events).
  void set_time(std::uint64_t tick, double now_s) noexcept {
    tick_ = tick;
    now_s_ = now_s;
  }
  // A new mission, the rejection note, then every waiting path, threat and state.
  void poll(InputReaders& r) noexcept;
  // Secured (docs/security.md#vehicles-are-separated): poll() takes a state only from a writer in
  // its vehicle's partition v<vehicle_id>, a threat only from one in its source's src<source_id>
  // (the readers' WriterPartitions, filled as writers match, off the loop); any other is a
  // forgery, rejected and counted (forged(), and as a rejected state or threat). A sample of a
  // writer the table does not know (its look-up failed, or more than 64 writers at once) is
  // rejected too, counted in unresolved() and as a rejected state or threat: never looked up here.
  void check_writers(bool on) noexcept { check_writers_ = on; }
  std::uint64_t forged() const noexcept { return forged_; }
  std::uint64_t unresolved() const noexcept { return unresolved_; }
  // The same check for one sample (poll() uses it; tests drive it with a table of their own):
  // true when the writer may speak for <prefix><id>, else the reason in last_error's kind.
  bool writer_speaks_for(const dds::WriterPartitions& w, const dds_sample_info_t& info, const char* topic,
                         dds::WriterPartitions::Prefix prefix, std::uint32_t id) noexcept;

  // ---- the steps of poll(), one sample each ----
  // At a tick boundary: the supervisor's mission replaces the current one (given back to be
  // freed); its Executive begins in the run (the threats known and the counters go on) and a
  // parked path of it is applied.
  void swap_in_mission() noexcept;
  // A rejected mission's reason into last_error.
  void take_rejection_note() noexcept;
  // The buffer a path sample is taken into (its sequences reserved), then offer_path().
  hexnav_msg_GlobalPath& path_slot() noexcept { return *path_in_; }
  void offer_path(bool valid_data) noexcept;
  // Threat samples are batched; end_threats() applies the batch in generation order.
  void offer_threat(const hexnav_msg_ThreatReport& m, const dds_sample_info_t& info) noexcept;
  void end_threats() noexcept;
  // This vehicle's state, or another vehicle's (kept for others()); a not-alive instance
  // (disposed, unregistered, its writer gone) of another vehicle takes it out of the sky.
  void offer_state(const hexnav_msg_VehicleState& m, const dds_sample_info_t& info) noexcept;
  void offer_state(const hexnav_msg_VehicleState& m, bool valid_data) noexcept {
    dds_sample_info_t info{};
    info.valid_data = valid_data;
    info.instance_state = DDS_IST_ALIVE;
    offer_state(m, info);
  }
  // A ground station's command: checked (check_flight_command), then given to the current
  // mission's Executive::command(); every command taken for this vehicle is answered in ack().
  void offer_command(const hexnav_msg_FlightCommand& m, bool valid_data) noexcept;
  // How far a command's seq may lead (CommandSeqRule::window); the wall clock the rule reads
  // (0: CLOCK_REALTIME; tests set one).
  void set_command_seq_window(std::uint64_t window) noexcept { command_seq_window_ = window; }
  void set_wall_us_for_test(std::uint64_t wall_us) noexcept { wall_us_ = wall_us; }
  // What a threat report may claim and a source may hold (before the loop starts).
  void set_threat_limits(const ThreatLimits& l) noexcept {
    threat_limits_ = l;
    run_.set_per_source(l.per_source);
  }

  // ---- what the tick uses ----
  Mission* mission() noexcept { return current_; }
  const Mission* mission() const noexcept { return current_; }
  // The current mission's id (0: none yet).
  std::uint64_t mission_id() const noexcept { return current_ != nullptr ? current_->mission_id : 0; }
  // Counts swaps: a tick that sees it change knows a new mission started.
  std::uint64_t mission_serial() const noexcept { return mission_serial_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }
  double period_s() const noexcept { return period_s_; }
  bool has_state() const noexcept { return has_state_; }
  const VehicleState& state() const noexcept { return state_; }
  double state_stamp_s() const noexcept { return state_stamp_s_; }
  std::uint64_t state_seq() const noexcept { return state_seq_; }  // of the accepted state
  // The other vehicles as the core takes them (ExecutiveInputs::others), as of now_s, in vehicle
  // id order: each one's newest accepted state, stamped in real time by arrival, in lockstep with
  // the time of the first step it is used in (the simulator has written it for that tick); those
  // not heard of for longer than the mission's state_timeout_s left out (a vehicle gone quiet is
  // not extrapolated for ever). In lockstep (set_sky) only the vehicles the clock names: the
  // simulator says who is in the sky (a landing's disposal may be lost to a best-effort
  // reader). Valid until the next poll().
  std::span<const OtherVehicle> others(double now_s) noexcept;
  // Vehicles known (alive instances heard of, fresh or not); at most kMaxOthers.
  int others_known() const noexcept { return other_count_; }
  std::uint32_t flown_plan_id() const noexcept { return flown_plan_id_; }
  // The run's threat table (ExecutiveRun::threats()).
  const ThreatTable& threats() const noexcept { return run_.threats(); }
  // Threats reported that the full table could not take: while any, the vehicle holds
  // (ExecutiveInputs::threats_unknown).
  const PendingThreats& pending_threats() const noexcept { return pending_; }
  bool threats_unknown() const noexcept { return pending_.unknown(); }
  SeenInputs seen() const noexcept;
  // Rejections, and the core's run counters (stale ticks, fallbacks, retries: summed over the
  // missions by the Executive, continue_run).
  // sync_timeouts is the pacer's: 0 here.
  ServiceCounters counters() const noexcept;
  const InputCounts& taken() const noexcept { return taken_; }
  const CommandAck& ack() const noexcept { return ack_; }
  const ErrorText& last_error() const noexcept { return last_error_; }
  const ErrorText& last_state_error() const noexcept { return last_state_error_; }
  const ErrorText& last_path_error() const noexcept { return last_path_error_; }
  const ErrorText& last_threat_error() const noexcept { return last_threat_error_; }

 private:
  void apply_path(const hexnav_msg_GlobalPath& m) noexcept;
  void apply_threat(const ThreatChange& c) noexcept;
  // Into the run (its table and the flying Executive): what it did. A refusal but `full` (which
  // the caller keeps pending) is counted with its reason in last_error.
  ThreatApplied to_run(const ThreatChange& c) noexcept;
  void refuse_threat(std::uint32_t source, std::int32_t id, const char* why) noexcept;
  void set_error(ErrorText& kind_error, const ErrorText& text) noexcept;
  std::uint32_t outstanding_request() const noexcept;
  LoopEvent event(LoopEvent::Kind kind) const noexcept;

  std::uint32_t vehicle_id_;
  bool by_arrival_;
  MissionChannel& channel_;
  EventRing& events_;
  std::uint64_t tick_ = 0;
  double now_s_ = 0.0;

  Mission* current_ = nullptr;
  std::uint64_t mission_serial_ = 0;
  std::int64_t period_ns_ = 100'000'000;  // the current mission's control period
  double period_s_ = 0.1;
  StateLimits limits_;
  // Vehicle state.
  bool has_state_ = false;
  VehicleState state_;
  double state_stamp_s_ = 0.0;
  std::uint64_t state_seq_ = 0;       // seq of the accepted state
  std::uint64_t seen_state_seq_ = 0;  // highest seq taken this mission (accepted or not)
  hexnav_msg_VehicleState accepted_msg_{};  // the accepted state as it came (a repeat of it is no news)
  SeqRestartDetector restart_;
  // The other vehicles: the newest accepted state of each, by vehicle id (fixed storage, a fleet
  // has at most 32 vehicles); a state of a vehicle beyond kMaxOthers is refused and counted.
  struct OtherSlot {
    OtherVehicle v;
    std::uint32_t id = 0;
    std::uint64_t seq = 0;
    bool fresh = false;  // lockstep: taken since the last step, stamped when used
  };
  static constexpr int kMaxOthers = kMaxMovingDisks;
  void offer_other(const hexnav_msg_VehicleState& m, const dds_sample_info_t& info) noexcept;
  std::array<OtherSlot, kMaxOthers> other_slots_{};
  int other_count_ = 0;
  std::array<OtherVehicle, kMaxOthers> others_out_{};
  std::array<SkyState, kMaxSky> sky_{};
  int sky_count_ = 0;
  bool sky_set_ = false;
  double state_timeout_s_ = ExecutiveConfig{}.state_timeout_s;  // the mission's, once one is in
  // Paths: taken into path_in_; one of another mission (or before any) is parked.
  dds::Sample<hexnav_msg_GlobalPath> path_in_;
  dds::Sample<hexnav_msg_GlobalPath> path_parked_;
  bool parked_ = false;
  std::uint32_t seen_plan_id_ = 0;   // highest plan_id taken for the current mission
  std::uint32_t last_plan_id_ = 0;   // newest plan flown or answered this mission
  std::uint32_t flown_plan_id_ = 0;  // the plan being flown
  // Threats: the table is the run's.
  ExecutiveRun& run_;
  ThreatBatch batch_;
  PendingThreats pending_;
  ThreatLimits threat_limits_;
  std::uint64_t max_generation_ = 0;
  // Ground-station commands.
  std::uint64_t command_seq_ = 0;  // the highest seq taken (of an accepted command in the window)
  std::uint64_t command_seq_window_ = kDefaultCommandSeqWindow;
  std::uint64_t wall_us_ = 0;
  CommandAck ack_;
  // Counters and errors.
  ServiceCounters counters_;
  InputCounts taken_;
  ErrorText last_error_;
  ErrorText last_state_error_, last_path_error_, last_threat_error_;
  ErrorText scratch_error_;
  // Who speaks for whom (check_writers()).
  bool check_writers_ = false;
  std::uint64_t forged_ = 0;
  std::uint64_t unresolved_ = 0;
};

}  // namespace hexnav::executive::adapter
