#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::flight {

// The paper's Fig. 10 for one flight: map, threat zones, the ICACO path (and replanned paths,
// dashed), the flown trajectory, the pop-ups and where the vehicle was when each appeared.
std::string flight_svg(const Scenario& scenario, const FlightResult& r);
// Figs. 11-12: speed and turn rate over time, with the limits drawn.
std::string speed_svg(const Scenario& scenario, const FlightResult& r);
std::string turn_rate_svg(const Scenario& scenario, const FlightResult& r);
// What `hexnav fly` prints: outcome, cost, times, clearance, replans, cycle times.
std::string flight_text(const Scenario& scenario, const FlightResult& r);
// The line `hexnav fly` prints after writing the outputs into dir.
std::string outputs_text(const std::filesystem::path& dir);

// Writes trajectory.csv, summary.json, flight.svg, speed.svg and turn_rate.svg into dir
// (created if missing), each whole or not at all. The Error names the file. summary_extra_json:
// members appended to summary.json (summary_json()).
Result<bool> write_flight_outputs(const std::filesystem::path& dir, const Scenario& scenario, const FlightResult& r,
                                  std::uint64_t seed, std::string_view summary_extra_json = {});

}  // namespace hexnav::flight
