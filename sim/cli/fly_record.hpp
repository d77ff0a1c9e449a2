#pragma once

// `hexnav fly --record FILE.mcap`: the offline flight written as the DDS system's topics would
// carry it (docs/recording.md#hexnav-fly---record), serialised by Cyclone's own CDR serializer.
#include <cstdint>
#include <filesystem>
#include <string>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::cli {

// Writes the recording; the number of messages, or an Error naming the file.
// The MissionRequest at t = 0 carries the scenario's fields, as hexnav-sim's ground station sends them.
Result<std::uint64_t> record_flight(const std::filesystem::path& file, const Scenario& scenario,
                                    const flight::FlightResult& r, std::uint64_t seed, bool exact_planner);

}  // namespace hexnav::cli
