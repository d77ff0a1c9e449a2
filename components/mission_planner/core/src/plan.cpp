#include "hexnav/mission_planner/plan.hpp"

#include <string>

namespace hexnav::planner {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::ok:
      return "ok";
    case Status::no_path:
      return "no_path";
    case Status::cancelled:
      return "cancelled";
    case Status::deadline_exceeded:
      return "deadline_exceeded";
    case Status::invalid_request:
      return "invalid_request";
  }
  return "unknown";
}

Result<void> check_problem(const Problem& problem) {
  if (problem.map == nullptr) return Error{"problem.map", "is null"};
  if (problem.costs == nullptr) return Error{"problem.costs", "is null"};
  const Grid& grid = problem.map->grid();
  if (problem.costs->direction_count() != grid.direction_count()) {
    return Error{"problem.costs", "has " + std::to_string(problem.costs->direction_count()) +
                                      " directions per cell but the map's grid has " + std::to_string(grid.direction_count())};
  }
  if (problem.costs->cell_count() != grid.cell_count()) {
    return Error{"problem.costs", "covers " + std::to_string(problem.costs->cell_count()) + " cells but the map has " +
                                      std::to_string(grid.cell_count())};
  }
  if (!grid.contains(problem.start)) return Error{"problem.start", to_string(problem.start) + " is off the grid", ErrorKind::out_of_range};
  if (!grid.contains(problem.goal)) return Error{"problem.goal", to_string(problem.goal) + " is off the grid", ErrorKind::out_of_range};
  if (!problem.map->is_free(problem.start)) return Error{"problem.start", to_string(problem.start) + " is an obstacle"};
  if (!problem.map->is_free(problem.goal)) return Error{"problem.goal", to_string(problem.goal) + " is an obstacle"};
  return {};
}

}  // namespace hexnav::planner
