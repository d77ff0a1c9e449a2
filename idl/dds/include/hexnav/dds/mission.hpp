#pragma once

// MissionRequest <-> Scenario, shared by the services (each reads the mission: the planner for
// the map, costs and fleet, the executive for the map, `uav:` overrides and separation, the
// bridge for the map; the simulator and the CLI send it). The request is typed fields only: no
// receiver parses a scenario file (only hexnav_scenario_file does, which none of them links).
// Errors name the sample and the field: "mission_request(vehicle 1, mission 7).obstacles[3]: ...".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/topics.hpp"

namespace hexnav::dds {

// "mission_request(vehicle V, mission M)", the prefix of every error about r.
std::string describe(const hexnav_msg_MissionRequest& r);

// The scenario a request describes, its fields validated as a scenario file's are (grid size,
// spacing, cells on the grid and free, goal reachable, threat distributions, finite numbers,
// separation_m > 0; a fleet's members as `vehicles:` entries: ids > 0 and unique, starts free and
// distinct, goals reachable, launch_s >= 0, the request's vehicle among them with the request's
// start and goal). mission_id 0 is rejected. With has_origin the typed origin is checked
// (finite, latitude in -90..90, longitude in -180..180, altitude in -1000..100000, flight height
// in 0..100000) and is the scenario's origin. The
// scenario is the vehicle's own (vehicle_scenario's: `vehicles` empty, start and goal the
// request's); fleet_of gives the fleet.
Result<Scenario> scenario_from_request(const hexnav_msg_MissionRequest& r);
// A fleet request's members in order (empty for one vehicle), as FleetVehicles (line 0). Valid
// when scenario_from_request accepted r.
std::vector<FleetVehicle> fleet_of(const hexnav_msg_MissionRequest& r);

// Fills r's fields from s: the map (obstacles, fences' cells included), start and goal, costs,
// threats, uav: overrides, name and source, origin, separation and, for a fleet, every member
// with r's vehicle's start and goal (vehicle_scenario's); pop-ups and true_vehicle: are the
// simulator's and are not sent. Set r.vehicle_id first: for a fleet scenario it must be one of
// its vehicles, else the Error names r's vehicle_id and nothing is filled. Strings and sequences
// are owned by r (free it with a Sample or dds_sample_free).
[[nodiscard]] std::optional<Error> set_scenario_fields(hexnav_msg_MissionRequest& r, const Scenario& s);
// Sets r's typed origin (has_origin, origin, origin_at_m, origin_flight_alt_m) from s's origin:
// (has_origin false without one). set_scenario_fields calls it.
void set_origin(hexnav_msg_MissionRequest& r, const Scenario& s);

// Copies text into a bounded IDL string (char[N]), truncated to fit, always terminated.
template <std::size_t N>
void set_bounded(char (&dst)[N], std::string_view text) {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) dst[i] = text[i];
  dst[n] = '\0';
}
// Replaces an unbounded IDL string (char*) with a copy of text.
void set_string(char*& dst, std::string_view text);

}  // namespace hexnav::dds
