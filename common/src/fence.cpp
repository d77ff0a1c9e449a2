#include "hexnav/common/fence.hpp"

#include <algorithm>
#include <cmath>

namespace hexnav {
namespace {

double orient(Vec2 a, Vec2 b, Vec2 c) { return (b - a).cross(c - a); }

bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

// Closed segments ab and cd share a point.
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d)), o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) || (o3 == 0 && on_segment(c, d, a)) ||
         (o4 == 0 && on_segment(c, d, b));
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * t);
}

struct CellPolygon {
  std::array<Vec2, 6> corners;
  int n;
  Vec2 at(int i) const { return corners[static_cast<std::size_t>(i % n)]; }
  // Convex, counter-clockwise: inside (or on the boundary) when left of every edge.
  bool contains(Vec2 p) const {
    for (int i = 0; i < n; ++i) {
      if (orient(at(i), at(i + 1), p) < 0.0) return false;
    }
    return true;
  }
};

CellPolygon polygon_of(const Grid& grid, Cell c) { return {grid.corners(c), grid.corner_count()}; }

bool ring_meets_cell_edges(const std::vector<Vec2>& ring, const CellPolygon& cell) {
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
    for (int i = 0; i < cell.n; ++i) {
      if (segments_meet(ring[k], ring[k + 1], cell.at(i), cell.at(i + 1))) return true;
    }
  }
  return false;
}

}  // namespace

double ring_signed_area2(const std::vector<Vec2>& ring) {
  double a = 0.0;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) a += ring[k].cross(ring[k + 1]);
  return a;
}

Result<void> check_ring(const std::vector<Vec2>& ring) {
  if (ring.size() < 4) {
    return Error{"", "a ring needs at least 4 points (3 corners and the first again to close it), got " + std::to_string(ring.size())};
  }
  if (!(ring.front() == ring.back())) return Error{"", "the ring is not closed: its last point must repeat its first"};
  if (std::abs(ring_signed_area2(ring)) <= 1e-9) return Error{"", "the ring encloses no area"};
  const std::size_t edges = ring.size() - 1;
  for (std::size_t i = 0; i < edges; ++i) {
    for (std::size_t j = i + 1; j < edges; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == edges - 1);
      if (adjacent) continue;
      if (segments_meet(ring[i], ring[i + 1], ring[j], ring[j + 1])) {
        return Error{"", "edges " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " of the ring cross (it must be a simple polygon)"};
      }
    }
  }
  return {};
}

bool point_in_ring(Vec2 p, const std::vector<Vec2>& ring) {
  bool inside = false;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
    const Vec2 a = ring[k], b = ring[k + 1];
    if (orient(a, b, p) == 0.0 && on_segment(a, b, p)) return true;
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
  }
  return inside;
}

bool cell_touches(const Grid& grid, Cell c, const Fence& f) {
  const CellPolygon cell = polygon_of(grid, c);
  if (f.shape == Fence::Shape::circle) {
    if (cell.contains(f.center_m)) return true;
    for (int i = 0; i < cell.n; ++i) {
      if (point_segment_distance(f.center_m, cell.at(i), cell.at(i + 1)) <= f.radius_m) return true;
    }
    return false;
  }
  if (ring_meets_cell_edges(f.ring_m, cell)) return true;
  if (point_in_ring(cell.at(0), f.ring_m)) return true;  // the cell inside the ring
  return cell.contains(f.ring_m.front());                // the ring inside the cell
}

bool cell_inside(const Grid& grid, Cell c, const Fence& f) {
  const CellPolygon cell = polygon_of(grid, c);
  if (f.shape == Fence::Shape::circle) {
    // A convex cell lies in a disc when its corners do.
    for (int i = 0; i < cell.n; ++i) {
      if (distance(cell.at(i), f.center_m) > f.radius_m) return false;
    }
    return true;
  }
  // With no ring edge meeting the cell's edges the cell's boundary is all inside or all outside
  // the ring, and so is the cell (the ring, a closed curve, cannot lie within it then).
  if (ring_meets_cell_edges(f.ring_m, cell)) return false;
  return point_in_ring(cell.at(0), f.ring_m);
}

std::vector<Cell> blocked_cells(const Grid& grid, const Fence& f) {
  // The fence's bounding box, widened by a cell's circumradius: cells whose centre is outside it
  // cannot meet the fence (exclusion: not blocked; inclusion: blocked), without the exact tests.
  Vec2 lo{f.center_m.x - f.radius_m, f.center_m.y - f.radius_m};
  Vec2 hi{f.center_m.x + f.radius_m, f.center_m.y + f.radius_m};
  if (f.shape == Fence::Shape::polygon) {
    lo = hi = f.ring_m.front();
    for (Vec2 p : f.ring_m) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  }
  const double margin = grid.cell_circumradius_m() * 1.001;
  std::vector<Cell> out;
  for (int i = 0; i < grid.cell_count(); ++i) {
    const Cell c = grid.cell(i);
    const Vec2 p = grid.center(c);
    const bool near = p.x >= lo.x - margin && p.x <= hi.x + margin && p.y >= lo.y - margin && p.y <= hi.y + margin;
    if (f.inclusion ? (!near || !cell_inside(grid, c, f)) : (near && cell_touches(grid, c, f))) out.push_back(c);
  }
  return out;
}

}  // namespace hexnav
