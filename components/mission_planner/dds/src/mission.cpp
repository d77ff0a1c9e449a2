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

PlanFunction planner_for(Algorithm a, const std::atomic<bool>* cancel, double deadline_ms, double max_gap_pct) {
  switch (a) {
    case Algorithm::icaco: return icaco_planner(cancel, deadline_ms, max_gap_pct);
    case Algorithm::caco: return caco_planner(cancel);
    case Algorithm::exact: return exact_planner(cancel);
  }
  return icaco_planner(cancel);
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
