#pragma once

// A VelocityCommand as the simulator flies and records it: what the vehicle needs (the rates) and
// what the clock and the record need (tick, replan id, mode, sub-path, cycle time). Plain C++: the
// clock loops (clock.hpp) use it without DDS; vehicle.cpp converts the wire sample.

#include <cstdint>

#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/executive.hpp"

namespace hexnav::hil {

struct Command {
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::uint64_t tick = 0;
  VelocityCommand rates;  // before the first command: at rest
  executive::Mode mode = executive::Mode::idle;
  executive::Reason reason = executive::Reason::none;
  int subpath = 0;
  std::uint32_t plan_id = 0;
  std::uint32_t replan_request_id = 0;
  bool fallback = false;
  double cycle_us = 0.0;
};

}  // namespace hexnav::hil
