#pragma once

#include <span>
#include <vector>

#include "hexnav/common/map.hpp"
#include "hexnav/common/threat.hpp"

namespace hexnav {

// Weights of F = k1 * f + k2 * C (eq. 4).
struct CostWeights {
  double k1 = 1.0;  // weight of the threat cost f
  double k2 = 1.0;  // weight of the length C (km)
};

// The parts of a path's cost. length_km is C; threat is f = sum_z E[eps_z] * km inside zone z;
// cost = k1 * f + k2 * C.
struct CostBreakdown {
  double cost = 0.0;
  double length_km = 0.0;
  double threat = 0.0;

  CostBreakdown& operator+=(const CostBreakdown& o) {
    cost += o.cost;
    length_km += o.length_km;
    threat += o.threat;
    return *this;
  }
};

// Length of the part of segment [a, b] inside the closed disk (center, radius), exactly.
double chord_length_in_disk(Vec2 a, Vec2 b, Vec2 center, double radius);

// F of any polyline (cell-centre path or flown trajectory), with exact chord lengths. The
// zones' expected costs are taken once at construction.
class CostModel {
 public:
  CostModel(std::vector<ThreatZone> zones, CostWeights weights);

  const std::vector<ThreatZone>& zones() const { return zones_; }
  CostWeights weights() const { return weights_; }

  CostBreakdown segment(Vec2 a, Vec2 b) const;
  CostBreakdown polyline(std::span<const Vec2> points) const;

 private:
  std::vector<ThreatZone> zones_;
  std::vector<double> expected_;  // E[eps_z] per zone, cost per km
  CostWeights weights_;
};

// Cost of every move of a map, precomputed: planners add these up. edge(i, d) is F of the
// segment between the centres of cell i and its neighbour in direction d; +inf when the move
// is not allowed (Map::step). F is additive over a cell path's segments, so the sum over a
// path's edges equals CostModel::polyline of its centres.
class EdgeCosts {
 public:
  EdgeCosts(const Map& map, const CostModel& model);
  // The costs of `map` under `model`, each move `known` has a cost for taken from it instead
  // of computed again: `known` must be the EdgeCosts of a map on the same grid under the same
  // model (a replan's map, the mission's with pop-ups closed, reuses the mission's costs). The
  // same values as EdgeCosts(map, model).
  EdgeCosts(const Map& map, const CostModel& model, const EdgeCosts& known);

  int direction_count() const { return dirs_; }
  int cell_count() const { return static_cast<int>(cost_.size()) / dirs_; }
  double edge(int cell_index, int dir) const { return cost_[cell_index * dirs_ + dir]; }
  // The lowest finite edge cost on the map (a lower bound per move, for heuristics).
  double min_edge() const { return min_edge_; }

 private:
  int dirs_;
  std::vector<double> cost_;
  double min_edge_;
};

}  // namespace hexnav
