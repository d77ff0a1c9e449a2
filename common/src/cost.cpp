#include "hexnav/common/cost.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace hexnav {

double chord_length_in_disk(Vec2 a, Vec2 b, Vec2 center, double radius) {
  // |a + t (b - a) - center|^2 = r^2, t in [0, 1].
  const Vec2 d = b - a;
  const Vec2 f = a - center;
  const double A = d.dot(d);
  if (A <= 0.0) return 0.0;
  const double B = f.dot(d);
  const double C = f.dot(f) - radius * radius;
  const double disc = B * B - A * C;
  if (disc <= 0.0) return 0.0;
  const double root = std::sqrt(disc);
  const double t0 = std::max(0.0, (-B - root) / A);
  const double t1 = std::min(1.0, (-B + root) / A);
  return t1 > t0 ? (t1 - t0) * std::sqrt(A) : 0.0;
}

CostModel::CostModel(std::vector<ThreatZone> zones, CostWeights weights) : zones_(std::move(zones)), weights_(weights) {
  expected_.reserve(zones_.size());
  for (const auto& z : zones_) expected_.push_back(z.cost_per_km.expected_value());
}

CostBreakdown CostModel::segment(Vec2 a, Vec2 b) const {
  CostBreakdown out;
  out.length_km = distance(a, b) / 1000.0;
  for (std::size_t i = 0; i < zones_.size(); ++i) {
    if (expected_[i] == 0.0) continue;
    out.threat += expected_[i] * chord_length_in_disk(a, b, zones_[i].center_m, zones_[i].radius_m) / 1000.0;
  }
  out.cost = weights_.k1 * out.threat + weights_.k2 * out.length_km;
  return out;
}

CostBreakdown CostModel::polyline(std::span<const Vec2> points) const {
  CostBreakdown total;
  for (std::size_t i = 1; i < points.size(); ++i) total += segment(points[i - 1], points[i]);
  return total;
}

EdgeCosts::EdgeCosts(const Map& map, const CostModel& model)
    : dirs_(map.grid().direction_count()),
      cost_(static_cast<std::size_t>(map.grid().cell_count()) * static_cast<std::size_t>(dirs_),
            std::numeric_limits<double>::infinity()),
      min_edge_(std::numeric_limits<double>::infinity()) {
  const Grid& g = map.grid();
  for (int i = 0; i < g.cell_count(); ++i) {
    if (!map.is_free(i)) continue;
    const Cell c = g.cell(i);
    const Vec2 a = g.center(c);
    for (int d = 0; d < dirs_; ++d) {
      const auto n = map.step(c, d);
      if (!n) continue;
      const double f = model.segment(a, g.center(*n)).cost;
      cost_[static_cast<std::size_t>(i) * dirs_ + d] = f;
      min_edge_ = std::min(min_edge_, f);
    }
  }
}

EdgeCosts::EdgeCosts(const Map& map, const CostModel& model, const EdgeCosts& known)
    : dirs_(map.grid().direction_count()),
      cost_(static_cast<std::size_t>(map.grid().cell_count()) * static_cast<std::size_t>(dirs_),
            std::numeric_limits<double>::infinity()),
      min_edge_(std::numeric_limits<double>::infinity()) {
  assert(known.dirs_ == dirs_ && known.cost_.size() == cost_.size());
  const Grid& g = map.grid();
  for (int i = 0; i < g.cell_count(); ++i) {
    if (!map.is_free(i)) continue;
    const Cell c = g.cell(i);
    for (int d = 0; d < dirs_; ++d) {
      const auto n = map.step(c, d);
      if (!n) continue;
      const std::size_t k = static_cast<std::size_t>(i) * dirs_ + d;
      const double f = known.cost_[k] < std::numeric_limits<double>::infinity() ? known.cost_[k]
                                                                                 : model.segment(g.center(c), g.center(*n)).cost;
      cost_[k] = f;
      min_edge_ = std::min(min_edge_, f);
    }
  }
}

}  // namespace hexnav
