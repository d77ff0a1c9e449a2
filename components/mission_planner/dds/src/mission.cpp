#include "hexnav/mission_planner/adapter/mission.hpp"

namespace hexnav::planner::adapter {

std::string_view to_string(Algorithm a) {
  switch (a) {
    case Algorithm::icaco: return "icaco";
    case Algorithm::caco: return "caco";
    case Algorithm::exact: return "exact";
  }
  return "?";
}

Planner planner_for(Algorithm a, double deadline_ms, double max_gap_pct) {
  switch (a) {
    case Algorithm::icaco: return icaco_planner(deadline_ms, max_gap_pct);
    case Algorithm::caco: return caco_planner();
    case Algorithm::exact: return exact_planner();
  }
  return icaco_planner();
}

std::shared_ptr<const CellGraph> mission_graph(const Mission& mission) {
  return std::make_shared<const CellGraph>(mission.scenario.map, mission.scenario.cost_model());
}

std::string_view to_string(ReplanReason r) {
  switch (r) {
    case ReplanReason::key_node_covered: return "key node covered";
    case ReplanReason::subpath_blocked: return "sub-path blocked";
    case ReplanReason::new_goal: return "new goal";
  }
  return "?";
}

}  // namespace hexnav::planner::adapter
