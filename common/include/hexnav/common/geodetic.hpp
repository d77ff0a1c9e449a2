#pragma once

// The map frame on the Earth (docs/scenarios.md#geodetic-origin): a scenario's `origin:` ties the
// map frame to WGS84. The map frame is then the local east-north tangent plane at the origin
// (x east, y north, metres; GeographicLib's LocalCartesian), shifted so that the origin lies at
// `at_m` of the map frame (default [0, 0], the centre of cell (0, 0)). Every point is taken at the
// origin's altitude: the flight is planar.

#include <memory>
#include <optional>

#include "hexnav/common/vec2.hpp"

namespace GeographicLib {
class LocalCartesian;
}

namespace hexnav {

// A WGS84 position: latitude and longitude in degrees, height above the ellipsoid in metres.
struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;
  bool operator==(const GeoPoint&) const = default;
};

// A scenario's `origin:`.
struct GeoOrigin {
  GeoPoint point;           // lat_deg in [-90, 90], lon_deg in [-180, 180], alt_m finite
  Vec2 at_m{};              // where the origin lies in the map frame, m
  double flight_alt_m = kDefaultFlightAltM;  // height of the flight above the origin, m (exports)
  static constexpr double kDefaultFlightAltM = 50.0;
  bool operator==(const GeoOrigin&) const = default;
};

// Map frame <-> WGS84 for one origin. Copies share the (immutable) GeographicLib projection.
class GeoFrame {
 public:
  explicit GeoFrame(const GeoOrigin& origin);

  const GeoOrigin& origin() const { return origin_; }
  // The map point of a latitude/longitude (at the origin's altitude): the east and north
  // components of its local cartesian coordinates, plus at_m.
  Vec2 to_map(double lat_deg, double lon_deg) const;
  // The latitude/longitude whose to_map() is p (the inverse, iterated to below 1e-9 m).
  GeoPoint to_geo(Vec2 p) const;

 private:
  GeoOrigin origin_;
  std::shared_ptr<const GeographicLib::LocalCartesian> lc_;
};

// GeographicLib's LocalCartesian at (lat0, lon0, h0) applied to (lat, lon, h): east, north, up in
// metres (for tests against the library's documented values).
struct Enu {
  double east_m, north_m, up_m;
};
Enu local_cartesian(double lat0_deg, double lon0_deg, double h0_m, double lat_deg, double lon_deg, double h_m);

}  // namespace hexnav
