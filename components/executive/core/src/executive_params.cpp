// The executive's parameter table (executive.hpp: executive_params()), apart from the flight
// logic in executive.cpp.
#include "hexnav/common/param_table.hpp"
#include "hexnav/executive/executive.hpp"

namespace hexnav::executive {

const params::Table<ExecutiveConfig>& executive_params() {
  using params::Range;
  using C = ExecutiveConfig;
  static const params::Table<ExecutiveConfig> table = [] {
    params::Table<C> t("executive");
    t.include(&C::limits, vehicle_limits_params());
    t.include(&C::idwa, idwa_params());
    t.add("acceptance_radius_m", "m", &C::acceptance_radius_m, Range::above(0), "ours (paper: none)", "a key node is reached inside this");
    t.add("state_timeout_s", "s", &C::state_timeout_s, Range::above(0), "ours (3.5 periods)", "older state is stale (>= control_period_s)");
    t.add("avoid_range_m", "m", &C::avoid_range_m, Range::at_least(0), "ours", "a known pop-up this close means mode avoiding (0: never)");
    t.add("block_timeout_s", "s", &C::block_timeout_s, Range::above(0), "ours", "no approach for this long: replan");
    t.add("progress_m", "m", &C::progress_m, Range::above(0), "ours", "what counts as approach");
    t.add("stall_speed_mps", "m/s", &C::stall_speed_mps, Range::at_least(0), "ours", "stall threshold");
    t.add("stall_timeout_s", "s", &C::stall_timeout_s, Range::above(0), "ours", "stall duration before a replan");
    t.add("max_replans", "", &C::max_replans, Range::closed(0, 1000), "ours", "replan requests per flight");
    t.add("replan_timeout_s", "s", &C::replan_timeout_s, Range::above(0), "ours",
          "no answer to a replan request for this long (mission time): ask again");
    t.add("replan_retries", "", &C::replan_retries, Range::closed(0, 100), "ours",
          "unanswered requests asked again before holding `replan_unanswered`");
    t.add("give_way_after_s", "s", &C::give_way_after_s, Range::above(0), "ours",
          "fleets: no approach for this long with another vehicle ahead within 2 separations is a standoff; the higher id gives way");
    t.add("give_way_timeout_s", "s", &C::give_way_timeout_s, Range::above(0), "ours",
          "fleets: the longest a vehicle gives way before it flies on");
    t.add("max_key_nodes", "", &C::max_key_nodes, Range::closed(2, 1 << 24), "ours", "capacity of the path buffer").internal();
    t.add("popup_capacity", "", &C::popup_capacity, Range::closed(1, 4096), "ours",
          "pop-ups known at once (`hexnav fly` raises it to the scenario's pop-up count, the DDS service to 64)")
        .internal();
    t.rule([](const C& c) -> Result<void> {
      if (c.state_timeout_s < c.idwa.control_period_s) return Error{"state_timeout_s", "must be at least control_period_s"};
      // The window's samples are preallocated: keep their number sane.
      const double nv = (c.limits.accel_mps2 + c.limits.decel_mps2) * c.idwa.control_period_s / c.idwa.speed_resolution_mps + 2;
      const double nw = 2.0 * c.limits.alpha_max_radps2 * c.idwa.control_period_s / c.idwa.omega_resolution_radps + 2;
      if (nv * nw > 20000) return Error{"speed_resolution_mps", "with omega_resolution_degps, the window would hold more than 20000 candidates"};
      return {};
    });
    return t;
  }();
  return table;
}

Result<void> ExecutiveConfig::validate() const { return executive_params().validate(*this); }

Result<ExecutiveConfig> ExecutiveConfig::from_overrides(const std::vector<UavOverride>& overrides, std::string_view source) {
  return executive_params().apply(overrides, source);
}

}  // namespace hexnav::executive
