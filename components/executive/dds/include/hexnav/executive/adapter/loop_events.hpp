#pragma once

// What the real-time loop tells its supervisor thread, for the log: events pushed into a
// lock-free ring by the loop (never printing, never allocating) and turned into text by the
// supervisor (docs/executive.md#logging-and-statistics). No DDS here.

#include <atomic>
#include <cstdint>
#include <string>

#include "hexnav/executive/adapter/fixed_text.hpp"
#include "hexnav/executive/adapter/lockfree.hpp"
#include "hexnav/executive/executive.hpp"

namespace hexnav::executive::adapter {

struct LoopEvent {
  enum class Kind : std::uint8_t {
    mission_started,   // a: mission id
    path_flown,        // a: plan id, b: key nodes
    path_unavailable,  // a: plan id; text: the planner's reason
    no_plan,           // a: plan id; text: the planner's reason
    replan_requested,  // a: request id, b: pop-ups in avoid; reason
    mode_changed,      // from_mode/from_reason -> mode/reason; text: the transition's name
    sync_timeout,      // tick; text: what was missing
    sim_finished,      // a: mission id (SimClock state SIM_FINISHED)
    seq_restarted,     // a: the last seq accepted before, b: the seq accepted now
    period_mismatch,   // a: SimClock.period_ns, b: the mission's control period (ns)
    flight_command,    // a: seq, b: 1 accepted / 0 rejected; text: the kind, or why rejected
  };
  Kind kind = Kind::mission_started;
  std::uint64_t tick = 0;
  double t_s = 0.0;
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  Mode mode = Mode::idle;
  Reason reason = Reason::none;
  Mode from_mode = Mode::idle;
  Reason from_reason = Reason::none;
  FixedText<160> text;
};

// The log line for an event (without the logger's name): "t=3.9 s tick 38: mode following ->
// avoiding". Allocates: the supervisor's side only.
std::string describe(const LoopEvent& e);
// Whether the event is worth a warning rather than an info line.
bool is_warning(const LoopEvent& e) noexcept;

// Loop -> supervisor. One producer (the loop), one consumer (the supervisor). When the ring is
// full the event is dropped and counted.
class EventRing {
 public:
  static constexpr std::size_t kCapacity = 256;

  // Loop side: never blocks or allocates. False when dropped.
  bool emit(const LoopEvent& e) noexcept {
    if (ring_.push(e)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  // Supervisor side.
  bool pop(LoopEvent& out) noexcept { return ring_.pop(out); }
  // Any thread.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  SpscRing<LoopEvent, kCapacity> ring_;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace hexnav::executive::adapter
