#include "hexnav/common/threat_field.hpp"

#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

namespace hexnav {

const char* to_string(ThreatKind kind) {
  switch (kind) {
    case ThreatKind::none: return "none";
    case ThreatKind::obstacle: return "obstacle";
    case ThreatKind::boundary: return "boundary";
    case ThreatKind::popup: return "popup";
  }
  return "?";
}

namespace {

using Object = fcl::CollisionObject<double>;
using Manager = fcl::DynamicAABBTreeCollisionManager<double>;

// FCL has no point or segment shape: queries are a sphere / capsule this thin, and the radius
// is added back to every distance. A point closer than this to a thing reports contact.
constexpr double kQueryRadius = 1e-3;

// fcl::distance hands DistanceRequest::distance_tolerance to GST_INDEP's GJK, which uses it as
// its relative stopping criterion and, squared, as the spacing below which a new support point
// counts as an old one and ends the search. FCL's default 1e-6 makes that 1 mm, the size of the
// query sphere, so GJK stops part-way round it: errors up to 5e-4 m on the hexagons and 6e-3 m
// on the curved shapes it was first tried on (cylinders). At 1e-14 (about FCL's own eps^(7/8) solver default) sqrt(tolerance)
// is far below the query radius; against analytic distances over 50,000 random points and
// 20,000 segments the worst error was 2e-12 m (prisms, boxes) and 8e-11 m (cylinders, since replaced by spheres), at a
// cost within the benchmark's noise.
constexpr double kGjkTolerance = 1e-14;

// Radius of a pop-up slot never set. Inactive slots stay in the tree (the callback skips them).
constexpr double kParkedRadius = 1.0;

struct Thing {
  ThreatKind kind = ThreatKind::none;
  Cell cell{};
  int slot = -1;
  Vec2 center{};
  bool active = true;
};

ThreatMask bit(ThreatKind kind) { return static_cast<ThreatMask>(1u << static_cast<unsigned>(kind)); }

// State of one broadphase query, shared by every leaf callback of that query.
struct Search {
  const Object* query = nullptr;
  ThreatMask mask = 0;
  // Running minimum of FCL distance (query surface to thing), the tree's pruning bound.
  double best = 0.0;
  const Thing* thing = nullptr;
  bool contact = false;
  Vec2 point{};
  const fcl::DistanceRequest<double>* request = nullptr;
  fcl::DistanceResult<double>* result = nullptr;
};

bool leaf_distance(Object* tree_obj, Object* other, void* data, double& dist) {
  auto& s = *static_cast<Search*>(data);
  // distanceRecurse passes (tree leaf, query); be robust to the other order.
  Object* obj = other == s.query ? tree_obj : other;
  const auto* thing = static_cast<const Thing*>(obj->getUserData());
  // The manager starts its bound at DBL_MAX and takes whatever the callback leaves in dist;
  // leaving the running minimum there is what makes range_m prune the tree.
  dist = s.best;
  if (!thing->active || !(s.mask & bit(thing->kind))) return false;
  // The leaf box test the tree does for interior nodes only: cheap, and it keeps the first
  // leaf reached from costing a narrowphase call when it is out of range.
  if (obj->getAABB().distance(s.query->getAABB()) >= s.best) return false;

  // update() only ever lowers min_distance, and ShapeShapeDistance returns early on a result
  // that already holds <= 0: a stale result would hide this pair entirely.
  s.result->clear();
  const double d = fcl::distance(obj, s.query, *s.request, *s.result);
  // Unsigned GJK answers -1, without nearest points, when the shapes touch or overlap (and
  // would, too, if it ran out of iterations: never seen in the brute-force tests).
  if (d <= 0.0) {
    s.best = 0.0;
    s.thing = thing;
    s.contact = true;
    s.point = thing->center;
    dist = 0.0;
    return true;
  }
  if (d < s.best) {
    s.best = d;
    s.thing = thing;
    const auto& p = s.result->nearest_points[0];  // on obj: it was passed first
    s.point = {p.x(), p.y()};
    dist = d;
  }
  return false;
}

}  // namespace

struct ThreatField::Impl {
  Grid grid;
  double half_height;
  int obstacles = 0;
  int boundaries = 0;
  int active_popups = 0;
  std::uint64_t queries = 0;

  // Things are referenced by user-data pointers: the vectors are sized once and never grow.
  std::vector<Thing> static_things;
  std::vector<std::unique_ptr<Object>> static_objects;
  Manager static_manager;

  std::vector<Thing> popup_things;
  std::vector<std::shared_ptr<fcl::Sphere<double>>> popup_shapes;
  std::vector<std::unique_ptr<Object>> popup_objects;
  Manager popup_manager;

  std::shared_ptr<fcl::Sphere<double>> sphere;
  std::shared_ptr<fcl::Capsule<double>> capsule;
  std::unique_ptr<Object> sphere_obj;
  std::unique_ptr<Object> capsule_obj;

  fcl::DistanceRequest<double> request;
  fcl::DistanceResult<double> result;

  Impl(const Map& map, int capacity, double half_h) : grid(map.grid()), half_height(half_h) {
    assert(capacity >= 0);
    assert(half_h > 0.0 && std::isfinite(half_h));
    request.enable_nearest_points = true;
    request.enable_signed_distance = false;  // docs/platform.md: signed + GST_INDEP aborts
    request.gjk_solver_type = fcl::GST_INDEP;
    request.distance_tolerance = kGjkTolerance;

    build_static(map);
    build_popups(capacity);

    sphere = std::make_shared<fcl::Sphere<double>>(kQueryRadius);
    capsule = std::make_shared<fcl::Capsule<double>>(kQueryRadius, 1.0);
    sphere_obj = std::make_unique<Object>(sphere);
    capsule_obj = std::make_unique<Object>(capsule);
  }

  std::shared_ptr<fcl::CollisionGeometry<double>> cell_shape() const {
    if (grid.layout() == Layout::square8) {
      const double s = grid.spacing_m();
      return std::make_shared<fcl::Box<double>>(s, s, 2.0 * half_height);
    }
    // All hexagons are congruent: one prism about the origin, placed by each object's
    // translation (a pure translation also keeps CollisionObject::computeAABB tight).
    const Cell origin{0, 0};
    const Vec2 o = grid.center(origin);
    const auto corners = grid.corners(origin);
    auto vertices = std::make_shared<std::vector<fcl::Vector3<double>>>();
    vertices->reserve(12);
    for (double z : {half_height, -half_height}) {
      for (int i = 0; i < 6; ++i) vertices->emplace_back(corners[i].x - o.x, corners[i].y - o.y, z);
    }
    // Faces as FCL wants them: count, then indices, counter-clockwise seen from outside.
    auto faces = std::make_shared<std::vector<int>>(std::vector<int>{6, 0, 1, 2, 3, 4, 5, 6, 11, 10, 9, 8, 7, 6});
    for (int i = 0; i < 6; ++i) {
      const int j = (i + 1) % 6;
      faces->insert(faces->end(), {4, 6 + i, 6 + j, j, i});
    }
    return std::make_shared<fcl::Convex<double>>(vertices, 8, faces);
  }

  void build_static(const Map& map) {
    const int rows = grid.rows();
    const int cols = grid.cols();
    const int ring = 2 * (cols + 2) + 2 * rows;
    static_things.reserve(static_cast<std::size_t>(grid.cell_count() - map.free_count() + ring));
    for (int i = 0; i < grid.cell_count(); ++i) {
      if (map.is_free(i)) continue;
      const Cell c = grid.cell(i);
      static_things.push_back({ThreatKind::obstacle, c, -1, grid.center(c), true});
      ++obstacles;
    }
    // Grid::center/corners are plain formulas, valid off the grid too.
    for (int col = -1; col <= cols; ++col) {
      for (int row : {-1, rows}) {
        static_things.push_back({ThreatKind::boundary, Cell{row, col}, -1, grid.center({row, col}), true});
      }
    }
    for (int row = 0; row < rows; ++row) {
      for (int col : {-1, cols}) {
        static_things.push_back({ThreatKind::boundary, Cell{row, col}, -1, grid.center({row, col}), true});
      }
    }
    boundaries = static_cast<int>(static_things.size()) - obstacles;

    const auto shape = cell_shape();
    std::vector<Object*> objs;
    objs.reserve(static_things.size());
    static_objects.reserve(static_things.size());
    for (auto& t : static_things) {
      auto obj = std::make_unique<Object>(shape);
      obj->setTranslation(fcl::Vector3<double>(t.center.x, t.center.y, 0.0));
      obj->computeAABB();
      obj->setUserData(&t);
      objs.push_back(obj.get());
      static_objects.push_back(std::move(obj));
    }
    static_manager.registerObjects(objs);
    static_manager.setup();
  }

  void build_popups(int capacity) {
    const auto n = static_cast<std::size_t>(capacity);
    popup_things.resize(n);
    popup_shapes.reserve(n);
    popup_objects.reserve(n);
    std::vector<Object*> objs;
    objs.reserve(n);
    for (int slot = 0; slot < capacity; ++slot) {
      auto& t = popup_things[static_cast<std::size_t>(slot)];
      t = {ThreatKind::popup, Cell{}, slot, Vec2{}, false};
      // One sphere per slot (radii differ, and resizing one must not resize the others). All
      // queries lie in the plane z = 0, where a sphere centred on it is exactly the pop-up's
      // disk; and FCL has closed forms for sphere-sphere and sphere-capsule, where a cylinder
      // would go through GJK (curved against curved: many iterations, 5-10x slower).
      auto shape = std::make_shared<fcl::Sphere<double>>(kParkedRadius);
      auto obj = std::make_unique<Object>(shape);
      obj->setUserData(&t);
      objs.push_back(obj.get());
      popup_shapes.push_back(std::move(shape));
      popup_objects.push_back(std::move(obj));
    }
    // update(obj) ends in setup(), which rebuilds the whole tree top-down (allocating node
    // vectors) once its height exceeds log2(n) + max_tree_nonbalanced_level, as moving pop-ups
    // over a large map soon makes it. Incremental rebalancing only reuses nodes; with a few
    // dozen leaves even a lopsided tree is cheap to search.
    popup_manager.max_tree_nonbalanced_level = std::numeric_limits<int>::max();
    if (!objs.empty()) {
      popup_manager.registerObjects(objs);
      popup_manager.setup();
    }
  }

  Proximity run(Object* query, double range_m, ThreatMask mask) {
    assert(range_m >= 0.0);  // also rejects NaN
    Search s;
    s.query = query;
    s.mask = mask;
    // Pruning works on FCL distances (query surface to thing), kQueryRadius less than ours.
    // A range at or below the query radius still has to find contacts: keep the bound > 0.
    s.best = range_m > kQueryRadius ? range_m - kQueryRadius : std::numeric_limits<double>::min();
    s.request = &request;
    s.result = &result;

    if (mask & kMaskTerrain) {
      ++queries;
      static_manager.distance(query, &s, &leaf_distance);
    }
    if ((mask & kMaskPopups) && active_popups > 0 && !s.contact) {
      ++queries;
      popup_manager.distance(query, &s, &leaf_distance);
    }

    Proximity out;
    if (s.thing == nullptr) {
      out.distance_m = range_m;
      return out;
    }
    out.contact = s.contact;
    out.distance_m = s.contact ? 0.0 : s.best + kQueryRadius;
    if (!s.contact && out.distance_m >= range_m) {
      out.distance_m = range_m;
      return out;
    }
    out.kind = s.thing->kind;
    out.cell = s.thing->cell;
    out.popup_slot = s.thing->slot;
    out.point_m = s.point;
    return out;
  }
};

ThreatField::ThreatField(const Map& map, int popup_capacity, double half_height_m)
    : impl_(std::make_unique<Impl>(map, popup_capacity, half_height_m)) {}
ThreatField::~ThreatField() = default;
ThreatField::ThreatField(ThreatField&&) noexcept = default;
ThreatField& ThreatField::operator=(ThreatField&&) noexcept = default;

const Grid& ThreatField::grid() const { return impl_->grid; }
int ThreatField::obstacle_count() const { return impl_->obstacles; }
int ThreatField::boundary_count() const { return impl_->boundaries; }
int ThreatField::popup_capacity() const { return static_cast<int>(impl_->popup_things.size()); }
int ThreatField::active_popup_count() const { return impl_->active_popups; }

bool ThreatField::popup_active(int slot) const {
  assert(slot >= 0 && slot < popup_capacity());
  return impl_->popup_things[static_cast<std::size_t>(slot)].active;
}

void ThreatField::set_popup(int slot, Vec2 center_m, double radius_m) {
  assert(slot >= 0 && slot < popup_capacity());
  assert(radius_m > 0.0 && std::isfinite(radius_m));
  const auto i = static_cast<std::size_t>(slot);
  auto& t = impl_->popup_things[i];
  if (!t.active) ++impl_->active_popups;
  t.active = true;
  t.center = center_m;
  // Setters refresh nothing (docs/platform.md): the geometry's local box, the object's world box
  // and the tree's leaf box all have to be recomputed, in that order.
  auto& shape = *impl_->popup_shapes[i];
  shape.radius = radius_m;
  shape.computeLocalAABB();
  auto& obj = *impl_->popup_objects[i];
  obj.setTranslation(fcl::Vector3<double>(center_m.x, center_m.y, 0.0));
  obj.computeAABB();
  impl_->popup_manager.update(&obj);
}

void ThreatField::remove_popup(int slot) {
  assert(slot >= 0 && slot < popup_capacity());
  auto& t = impl_->popup_things[static_cast<std::size_t>(slot)];
  // Unregistering would free a hash-table node and re-registering allocate one; an inactive
  // slot stays in the tree and the callback skips it.
  if (t.active) --impl_->active_popups;
  t.active = false;
}

void ThreatField::clear_popups() {
  for (auto& t : impl_->popup_things) t.active = false;
  impl_->active_popups = 0;
}

Proximity ThreatField::nearest(Vec2 p, double range_m, ThreatMask mask) {
  // A NaN box prunes every node: the answer would be "nothing in range".
  assert(std::isfinite(p.x) && std::isfinite(p.y));
  auto& obj = *impl_->sphere_obj;
  obj.setTranslation(fcl::Vector3<double>(p.x, p.y, 0.0));
  obj.computeAABB();
  return impl_->run(&obj, range_m, mask);
}

Proximity ThreatField::nearest_along(Vec2 a, Vec2 b, double range_m, ThreatMask mask) {
  assert(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(b.x) && std::isfinite(b.y));
  const Vec2 d = b - a;
  const double length = d.norm();
  if (!(length > 1e-12)) return nearest(a, range_m, mask);
  const double ux = d.x / length;
  const double uy = d.y / length;
  // FCL capsules lie along their local z axis: map local z to the segment's direction and
  // local y to world up (columns are the images of the local axes; right-handed).
  fcl::Matrix3<double> r;
  r << -uy, 0.0, ux,
        ux, 0.0, uy,
       0.0, 1.0, 0.0;
  auto& shape = *impl_->capsule;
  shape.lz = length;
  shape.computeLocalAABB();
  auto& obj = *impl_->capsule_obj;
  const Vec2 mid = a + d * 0.5;
  obj.setTransform(r, fcl::Vector3<double>(mid.x, mid.y, 0.0));
  obj.computeAABB();
  return impl_->run(&obj, range_m, mask);
}

std::uint64_t ThreatField::query_count() const { return impl_->queries; }

}  // namespace hexnav
