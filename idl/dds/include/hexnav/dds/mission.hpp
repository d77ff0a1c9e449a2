#pragma once

// MissionRequest <-> Scenario, shared by the three services (each reads the mission: the
// planner for the map and costs, the executive for the map and `uav:` overrides, the simulator
// sends it). Errors name the sample and the field: "mission_request(vehicle 1, mission 7).obstacles[3]: ...".

#include <string>
#include <string_view>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/topics.hpp"

namespace hexnav::dds {

// "mission_request(vehicle V, mission M)", the prefix of every error about r.
std::string describe(const hexnav_msg_MissionRequest& r);

// The scenario a request describes: its scenario_yaml parsed (errors "SOURCE:LINE: ..." with
// SOURCE the request's `source`, or the describe() text), or, when that is empty, the field
// form validated like a scenario file (grid size, spacing, cells on the grid and free, goal
// reachable, threat distributions, finite numbers). mission_id 0 is rejected. With has_origin
// the typed origin is checked (finite, latitude in -90..90, longitude in -180..180) and is the
// scenario's origin; a YAML form whose own origin: differs from it is rejected.
Result<Scenario> scenario_from_request(const hexnav_msg_MissionRequest& r);

// Sets r's scenario_yaml and source (strings owned by r: free it with a Sample or dds_sample_free).
void set_scenario_yaml(hexnav_msg_MissionRequest& r, std::string_view yaml, std::string_view source);
// Fills r's field form from s (pop-ups are the simulator's and are not sent), its origin too.
void set_scenario_fields(hexnav_msg_MissionRequest& r, const Scenario& s);
// Sets r's typed origin (has_origin, origin, origin_at_m) from s's origin: (has_origin false
// without one). For the YAML form, call it beside set_scenario_yaml.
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
