#pragma once

// A VelocityCommand as the simulator flies and records it: the flight loop's Command
// (sim/flight loop.hpp: the rates, tick, replan id, mode, sub-path, cycle time). Plain C++: the
// clock sources (clock.hpp) use it without DDS; vehicle.cpp converts the wire sample.

#include "hexnav/flight/loop.hpp"

namespace hexnav::hil {

using flight::Command;

}  // namespace hexnav::hil
