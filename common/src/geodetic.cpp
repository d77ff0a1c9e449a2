#include "hexnav/common/geodetic.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

namespace hexnav {

GeoFrame::GeoFrame(const GeoOrigin& origin)
    : origin_(origin),
      lc_(std::make_shared<const GeographicLib::LocalCartesian>(origin.point.lat_deg, origin.point.lon_deg, origin.point.alt_m)) {}

Vec2 GeoFrame::to_map(double lat_deg, double lon_deg) const {
  double x = 0.0, y = 0.0, z = 0.0;
  lc_->Forward(lat_deg, lon_deg, origin_.point.alt_m, x, y, z);
  return Vec2{x, y} + origin_.at_m;
}

GeoPoint GeoFrame::to_geo(Vec2 p) const {
  // The point at the origin's altitude whose east/north components are p: its up component z
  // is below the tangent plane (about d^2 / 2R); find it by fixed-point iteration (each step
  // shrinks the error by ~d/R, so a few steps reach rounding).
  const Vec2 en = p - origin_.at_m;
  double lat = 0.0, lon = 0.0, h = 0.0, z = 0.0;
  for (int i = 0; i < 8; ++i) {
    lc_->Reverse(en.x, en.y, z, lat, lon, h);
    double x2 = 0.0, y2 = 0.0, z2 = 0.0;
    lc_->Forward(lat, lon, origin_.point.alt_m, x2, y2, z2);
    const bool done = std::abs(z2 - z) < 1e-9;
    z = z2;
    if (done) break;
  }
  lc_->Reverse(en.x, en.y, z, lat, lon, h);
  return {lat, lon, origin_.point.alt_m};
}

Enu local_cartesian(double lat0_deg, double lon0_deg, double h0_m, double lat_deg, double lon_deg, double h_m) {
  const GeographicLib::LocalCartesian lc(lat0_deg, lon0_deg, h0_m);
  Enu e{};
  lc.Forward(lat_deg, lon_deg, h_m, e.east_m, e.north_m, e.up_m);
  return e;
}

}  // namespace hexnav
