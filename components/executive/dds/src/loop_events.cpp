#include "hexnav/executive/adapter/loop_events.hpp"

#include <fmt/format.h>

#include "hexnav/executive/adapter/seq_restart.hpp"

namespace hexnav::executive::adapter {

namespace {

std::string mode_text(Mode m, Reason r) {
  return r != Reason::none ? fmt::format("{}/{}", to_string(m), to_string(r)) : std::string(to_string(m));
}

}  // namespace

std::string describe(const LoopEvent& e) {
  const std::string at = fmt::format("t={:.1f} s tick {}: ", e.t_s, e.tick);
  using K = LoopEvent::Kind;
  switch (e.kind) {
    case K::mission_started:
      return fmt::format("mission {} swapped in at a tick boundary", e.a);
    case K::path_flown:
      return fmt::format("flying plan {} ({} key nodes)", e.a, e.b);
    case K::path_unavailable:
      return fmt::format("{}plan {}: the planner has no path, holding ({})", at, e.a, e.text.view());
    case K::no_plan:
      return fmt::format("plan {}: the mission has no initial path ({})", e.a, e.text.view());
    case K::replan_requested:
      return fmt::format("{}replan request {} ({}, {} pop-ups to avoid)", at, e.a, to_string(e.reason), e.b);
    case K::mode_changed:
      return e.text.view().empty()
                 ? fmt::format("{}mode {} -> {}", at, mode_text(e.from_mode, e.from_reason), mode_text(e.mode, e.reason))
                 : fmt::format("{}mode {} -> {} ({})", at, mode_text(e.from_mode, e.from_reason), mode_text(e.mode, e.reason),
                               e.text.view());
    case K::sync_timeout:
      return fmt::format("{}lockstep sync timed out, stepping without {}", at, e.text.view());
    case K::seq_restarted:
      return fmt::format("{}vehicle state numbering restarted: seq {} accepted after {} increasing states below the last accepted {}",
                         at, e.b, SeqRestartDetector::kSamples, e.a);
    case K::period_mismatch:
      return fmt::format("{}SimClock.period_ns {} is not the mission's control period ({} ns): stepping on the mission's", at, e.a,
                         e.b);
    case K::flight_command:
      return fmt::format("{}flight command {} {}: {}", at, e.a, e.b != 0 ? "accepted" : "rejected", e.text.view());
    case K::sim_finished:
      return fmt::format("{}the simulator finished mission {}", at, e.a);
  }
  return at + "unknown loop event";
}

bool is_warning(const LoopEvent& e) noexcept {
  using K = LoopEvent::Kind;
  return e.kind == K::sync_timeout || e.kind == K::seq_restarted || e.kind == K::period_mismatch || e.kind == K::no_plan ||
         e.kind == K::path_unavailable || (e.kind == K::flight_command && e.b == 0);
}

}  // namespace hexnav::executive::adapter
