#pragma once

// When the executive's loop ticks (docs/executive.md#real-time-loop---realtime-the-default and
// #lockstep-loop---lockstep). Plain values in and out: the service's loop thread feeds it the
// clock it reads and runs the tick body when told; nothing here touches DDS, allocates or throws.
//
//   real time  RealtimePacer: absolute CLOCK_MONOTONIC deadlines every control period / speed
//              (rt::PeriodicDeadline); a tick whose work runs past the next release is an
//              overrun, and the releases it missed are skipped (OverrunPolicy::skip) (a controller acts on fresh data rather than running stale
//              ticks back to back). The executive's clock is speed * (wake - start).
//   lockstep   LockstepPacer: one tick per new SimClock tick of a running mission, after a
//              bounded wait until the inputs SimClock announces (state seq, threat generation,
//              plan id, a fleet's other vehicles' state seqs) have been taken. The same tick
//              again is the simulator's hand-over asking for the answer once more (repeat).

#include <array>
#include <cstdint>

#include "hexnav/executive/adapter/fixed_text.hpp"
#include "hexnav/rt/periodic.hpp"

namespace hexnav::executive::adapter {

// ---- real time ----------------------------------------------------------------------------------

class RealtimePacer {
 public:
  struct Tick {
    std::uint64_t k = 0;        // ticks run before this one (skipped releases are not ticks)
    std::int64_t deadline_ns = 0;
    std::int64_t wake_ns = 0;
    double now_s = 0.0;         // the executive's clock: simulated seconds since start()
    std::int64_t jitter_ns() const noexcept { return wake_ns - deadline_ns; }
  };
  struct Finish {
    bool overrun = false;
    std::uint64_t skipped = 0;  // releases skipped for it
  };

  // speed: simulated seconds per wall second (> 0).
  explicit RealtimePacer(double speed) noexcept : speed_(speed) {}

  // The release period for a control period: control_period_ns / speed, at least 1 ns.
  static std::int64_t release_period_ns(std::int64_t control_period_ns, double speed) noexcept;

  // The first release is due at now_ns (CLOCK_MONOTONIC).
  void start(std::int64_t now_ns, std::int64_t control_period_ns) noexcept;
  // Sleeps until the next release (clock_nanosleep, TIMER_ABSTIME) and says when it woke.
  Tick wait() noexcept;
  // The tick that began at the last wait() ended at end_ns; control_period_ns is the current
  // mission's (a new one applies from the next release: it is due one new period after this
  // tick's deadline). An end past the next release is an overrun; the missed releases are
  // skipped and the next is the first still ahead of end_ns.
  Finish finish(std::int64_t end_ns, std::int64_t control_period_ns) noexcept;

  std::int64_t next_deadline_ns() const noexcept { return deadline_.next_deadline_ns(); }
  std::int64_t period_ns() const noexcept { return deadline_.period_ns(); }

 private:
  double speed_;
  std::int64_t start_ns_ = 0;
  rt::PeriodicDeadline deadline_{1, rt::OverrunPolicy::skip};
  std::uint64_t k_ = 0;
};

// ---- lockstep -----------------------------------------------------------------------------------

// A vehicle and a state seq of it (SimClock.sky; what the input stage has seen of the others).
struct VehicleSeq {
  std::uint32_t vehicle_id = 0;
  std::uint64_t seq = 0;
};
// At most this many other vehicles: SimClock.sky's bound (idl/sim_clock.idl), above the
// executive's own (kMaxMovingDisks, 31).
inline constexpr int kMaxSky = 32;

// Another vehicle in the sky at a lockstep tick, as the clock carries it (SimClock.sky): the
// VehicleState the simulator wrote for it at this tick, field for field (seq 0: withheld, no
// state). The executive takes the fleet's other vehicles from these in lockstep.
struct SkyState {
  std::uint32_t vehicle_id = 0;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

// A SimClock sample, as the pacer reads it.
struct ClockTick {
  enum class State : std::uint8_t { running, finished, other };
  std::uint32_t vehicle_id = 0;
  State state = State::other;
  std::uint64_t mission_id = 0;
  std::uint64_t tick = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t period_ns = 0;
  std::uint64_t state_seq = 0;          // the state written for this tick (0: withheld)
  std::uint64_t threat_generation = 0;  // the newest threat report written
  std::uint32_t plan_id = 0;            // the newest plan the simulator saw (0: none)
  // A lockstep fleet: the other vehicles in the sky and the state written for each.
  std::array<SkyState, kMaxSky> sky{};
  int sky_count = 0;
};

// What the input stage has taken in the current mission ("taken" counts rejected samples too).
struct SeenInputs {
  std::uint64_t state_seq = 0;          // highest VehicleState.seq
  std::uint64_t threat_generation = 0;  // highest ThreatReport.generation
  bool has_mission = false;
  std::uint64_t mission_id = 0;         // the current mission
  std::uint32_t plan_id = 0;            // highest GlobalPath.plan_id for it
  // The other vehicles heard of: each one's highest state seq taken.
  std::array<VehicleSeq, kMaxSky> others{};
  int others_count = 0;
};

// The sync rule: everything `c` announces has been taken.
bool synced(const ClockTick& c, const SeenInputs& seen) noexcept;
// What is missing, for the log: "vehicle state seq 7 (seen 6) threat generation 3 (seen 2) mission 1 plan 2".
void describe_missing(const ClockTick& c, const SeenInputs& seen, FixedText<160>& out) noexcept;

// Where a sync wait gets its inputs and its time: the service polls its readers and waits on
// their data conditions; tests play it with a fake clock.
class SyncSource {
 public:
  virtual SeenInputs seen() const noexcept = 0;
  // Takes whatever input is waiting.
  virtual void poll() noexcept = 0;
  // Blocks until input may have arrived, at most max_ns. False: the service is stopping.
  virtual bool wait(std::int64_t max_ns) noexcept = 0;
  virtual std::int64_t now_ns() const noexcept = 0;

 protected:
  ~SyncSource() = default;
};

class LockstepPacer {
 public:
  // The longest single wait of a sync (a stop is noticed within it).
  static constexpr std::int64_t kSyncSlice_ns = 10'000'000;

  struct Decision {
    bool step = false;             // run a tick for it
    bool finished = false;         // the simulator finished this mission (first notice)
    bool period_mismatch = false;  // SimClock.period_ns is not the mission's (first notice per mission)
    bool repeat = false;           // the tick stepped last, again: the simulator asks for its answer once more
  };
  // A SimClock sample of this vehicle. control_period_ns: the current mission's.
  Decision on_clock(const ClockTick& c, std::int64_t control_period_ns) noexcept;
  // The tick for `c` ran: the same (mission, tick) again is not a new tick (a repeat).
  void stepped(const ClockTick& c) noexcept;

  enum class Sync : std::uint8_t { synced, timed_out, stopped };
  // Polls and waits (slices of at most kSyncSlice_ns) until synced(c, src.seen()) or timeout_ns
  // passed (timed_out: the caller counts it and steps anyway) or src.wait() says stop.
  static Sync sync(const ClockTick& c, SyncSource& src, std::int64_t timeout_ns) noexcept;

 private:
  bool have_clock_ = false;
  std::uint64_t clock_mission_ = 0;
  std::uint64_t clock_tick_ = 0;
  std::uint64_t finished_mission_ = 0;
  std::uint64_t period_warned_mission_ = 0;
};

}  // namespace hexnav::executive::adapter
