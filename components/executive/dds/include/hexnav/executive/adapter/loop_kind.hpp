#pragma once

#include <cstdint>

namespace hexnav::executive::adapter {

// How the executive's loop is paced: CLOCK_MONOTONIC deadlines, or one tick per SimClock tick.
enum class LoopKind : std::uint8_t { realtime, lockstep };

inline const char* to_string(LoopKind k) { return k == LoopKind::lockstep ? "lockstep" : "realtime"; }

}  // namespace hexnav::executive::adapter
