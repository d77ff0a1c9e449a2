// What a scenario is, beside how it is read (scenario_file.cpp): the parts of hexnav_common that
// the services use on a scenario they were sent as fields.
#include "hexnav/common/scenario.hpp"

#include "hexnav/common/param_table.hpp"

namespace hexnav {

Scenario vehicle_scenario(const Scenario& scenario, std::size_t i) {
  Scenario one = scenario;
  if (scenario.is_fleet()) {
    one.start = scenario.vehicles.at(i).start;
    one.goal = scenario.vehicles.at(i).goal;
    one.vehicles.clear();
  }
  return one;
}

Result<VehicleLimits> true_vehicle_limits(const Scenario& s, const VehicleLimits& believed) {
  return vehicle_limits_params().apply(s.true_vehicle, s.source, believed, "true_vehicle");
}

}  // namespace hexnav
