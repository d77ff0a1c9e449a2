#include "hexnav/dds/mission.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <regex>
#include <string>

namespace hexnav::dds {

std::string describe(const hexnav_msg_MissionRequest& r) {
  return "mission_request(vehicle " + std::to_string(r.vehicle_id) + ", mission " + std::to_string(r.mission_id) + ")";
}

void set_string(char*& dst, std::string_view text) {
  if (dst) dds_free(dst);
  dst = static_cast<char*>(dds_alloc(text.size() + 1));
  std::memcpy(dst, text.data(), text.size());
  dst[text.size()] = '\0';
}

namespace {

template <class Seq, class Elem>
void assign(Seq& seq, const std::vector<Elem>& v) {
  if (seq._release && seq._buffer) dds_free(seq._buffer);
  seq._buffer = v.empty() ? nullptr : static_cast<Elem*>(dds_alloc(sizeof(Elem) * v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) seq._buffer[i] = v[i];
  seq._length = seq._maximum = static_cast<uint32_t>(v.size());
  seq._release = true;
}

hexnav_msg_Distribution to_msg(DistKind k) {
  switch (k) {
    case DistKind::constant: return hexnav_msg_DIST_CONSTANT;
    case DistKind::linear: return hexnav_msg_DIST_LINEAR;
    case DistKind::zigzag: return hexnav_msg_DIST_ZIGZAG;
    case DistKind::normal: return hexnav_msg_DIST_NORMAL;
    case DistKind::lognormal: return hexnav_msg_DIST_LOGNORMAL;
  }
  return hexnav_msg_DIST_CONSTANT;
}

int param_count(hexnav_msg_Distribution d) {
  switch (d) {
    case hexnav_msg_DIST_CONSTANT: return 1;
    case hexnav_msg_DIST_LINEAR: return 2;
    case hexnav_msg_DIST_ZIGZAG: return 3;
    case hexnav_msg_DIST_NORMAL: return 2;
    case hexnav_msg_DIST_LOGNORMAL: return 2;
  }
  return -1;
}

std::string cell_text(hexnav_msg_Cell c) { return "[" + std::to_string(c.row) + ", " + std::to_string(c.col) + "]"; }

}  // namespace

std::optional<Error> set_scenario_fields(hexnav_msg_MissionRequest& r, const Scenario& s) {
  // A fleet's member: its own start and goal, and every member for the planner.
  std::size_t own = 0;
  if (s.is_fleet()) {
    own = s.vehicles.size();
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
      if (s.vehicles[i].id >= 0 && static_cast<std::uint32_t>(s.vehicles[i].id) == r.vehicle_id) own = i;
    }
    if (own == s.vehicles.size())
      return Error{describe(r) + ".vehicle_id", std::to_string(r.vehicle_id) + " is not one of " + s.source + "'s vehicles"};
  }
  const Grid& g = s.map.grid();
  r.layout = g.layout() == Layout::hex ? hexnav_msg_LAYOUT_HEX : hexnav_msg_LAYOUT_SQUARE8;
  r.rows = g.rows();
  r.cols = g.cols();
  r.spacing_m = g.spacing_m();
  std::vector<hexnav_msg_Cell> obstacles;
  for (int i = 0; i < g.cell_count(); ++i) {
    if (!s.map.is_free(i)) obstacles.push_back({g.cell(i).row, g.cell(i).col});
  }
  assign(r.obstacles, obstacles);
  const Cell start = s.is_fleet() ? s.vehicles[own].start : s.start;
  const Cell goal = s.is_fleet() ? s.vehicles[own].goal : s.goal;
  r.start = {start.row, start.col};
  r.goal = {goal.row, goal.col};
  r.k1 = s.weights.k1;
  r.k2 = s.weights.k2;
  std::vector<hexnav_msg_ThreatZoneSpec> threats;
  for (const ThreatZone& z : s.threats) {
    hexnav_msg_ThreatZoneSpec t{};
    set_bounded(t.name, z.name);
    t.center_m = {z.center_m.x, z.center_m.y};
    t.radius_m = z.radius_m;
    t.dist = to_msg(z.cost_per_km.kind());
    const auto p = z.cost_per_km.params();
    for (std::size_t i = 0; i < p.size() && i < 3; ++i) t.params[i] = p[i];
    threats.push_back(t);
  }
  assign(r.threats, threats);
  std::vector<hexnav_msg_UavParam> uav;
  for (const UavOverride& o : s.uav) {
    hexnav_msg_UavParam u{};
    set_bounded(u.name, o.key);
    u.value = o.value;
    uav.push_back(u);
  }
  assign(r.uav, uav);
  std::vector<hexnav_msg_FleetMember> fleet;
  for (const FleetVehicle& v : s.vehicles) {
    fleet.push_back({static_cast<std::uint32_t>(v.id), {v.start.row, v.start.col}, {v.goal.row, v.goal.col}, v.launch_s});
  }
  assign(r.fleet, fleet);
  r.separation_m = s.separation_m;
  set_string(r.source, s.source);
  set_string(r.name, s.name);
  set_origin(r, s);
  return std::nullopt;
}

void set_origin(hexnav_msg_MissionRequest& r, const Scenario& s) {
  r.has_origin = s.origin.has_value();
  const GeoOrigin o = s.origin.value_or(GeoOrigin{});
  r.origin = {o.point.lat_deg, o.point.lon_deg, o.point.alt_m};
  r.origin_at_m = {o.at_m.x, o.at_m.y};
  r.origin_flight_alt_m = o.flight_alt_m;
}

namespace {

// The typed origin of a request, checked; nullopt when has_origin is false.
Result<std::optional<GeoOrigin>> origin_from_request(const hexnav_msg_MissionRequest& r, const std::string& who) {
  if (!r.has_origin) return std::optional<GeoOrigin>{};
  const auto num = [](double v) { return std::to_string(v); };
  if (!(std::isfinite(r.origin.lat_deg) && r.origin.lat_deg >= -90.0 && r.origin.lat_deg <= 90.0))
    return Error{who + ".origin.lat_deg", "must be in -90..90, got " + num(r.origin.lat_deg)};
  if (!(std::isfinite(r.origin.lon_deg) && r.origin.lon_deg >= -180.0 && r.origin.lon_deg <= 180.0))
    return Error{who + ".origin.lon_deg", "must be in -180..180, got " + num(r.origin.lon_deg)};
  if (!(std::isfinite(r.origin.alt_m) && r.origin.alt_m >= -1000.0 && r.origin.alt_m <= 100000.0))
    return Error{who + ".origin.alt_m", "must be in -1000..100000, got " + num(r.origin.alt_m)};
  if (!std::isfinite(r.origin_at_m.x_m) || !std::isfinite(r.origin_at_m.y_m)) return Error{who + ".origin_at_m", "must be finite"};
  if (!(std::isfinite(r.origin_flight_alt_m) && r.origin_flight_alt_m >= 0.0 && r.origin_flight_alt_m <= 100000.0))
    return Error{who + ".origin_flight_alt_m", "must be in 0..100000, got " + num(r.origin_flight_alt_m)};
  GeoOrigin o;
  o.point = {r.origin.lat_deg, r.origin.lon_deg, r.origin.alt_m};
  o.at_m = {r.origin_at_m.x_m, r.origin_at_m.y_m};
  o.flight_alt_m = r.origin_flight_alt_m;
  return std::optional<GeoOrigin>{o};
}

// The request's typed origin applied to its scenario.
Result<Scenario> with_origin(Result<Scenario> s, const hexnav_msg_MissionRequest& r, const std::string& who) {
  if (!s) return s;
  auto origin = origin_from_request(r, who);
  if (!origin) return origin.error();
  s->origin = std::move(*origin);
  return s;
}

Result<Scenario> scenario_of_request(const hexnav_msg_MissionRequest& r);

}  // namespace

Result<Scenario> scenario_from_request(const hexnav_msg_MissionRequest& r) {
  return with_origin(scenario_of_request(r), r, describe(r));
}

namespace {

// A fleet's members, checked as a scenario file's vehicles are (ids > 0 and unique, starts free
// and distinct, goals free and reachable, launch_s finite and >= 0), and the request's vehicle
// one of them with the request's own start and goal.
template <class Bad>
std::optional<Error> check_fleet(const hexnav_msg_MissionRequest& r, const Scenario& s, const Bad& bad) {
  if (r.fleet._length == 0) return std::nullopt;
  if (r.fleet._length > static_cast<std::uint32_t>(kMaxFleetVehicles))
    return bad("fleet", "has " + std::to_string(r.fleet._length) + " members, at most " + std::to_string(kMaxFleetVehicles));
  const Grid& g = s.map.grid();
  uint32_t own = r.fleet._length;  // the request's vehicle's member
  for (uint32_t i = 0; i < r.fleet._length; ++i) {
    const hexnav_msg_FleetMember& v = r.fleet._buffer[i];
    const std::string field = "fleet[" + std::to_string(i) + "]";
    if (v.vehicle_id == 0 || v.vehicle_id > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max()))
      return bad(field + ".vehicle_id", "must be in 1..2^31 - 1, got " + std::to_string(v.vehicle_id));
    const auto cell_ok = [&](const char* name, hexnav_msg_Cell c) -> std::optional<Error> {
      if (!g.contains({c.row, c.col})) return bad(field + "." + name, cell_text(c) + " is off the grid");
      if (!s.map.is_free({c.row, c.col})) return bad(field + "." + name, cell_text(c) + " is an obstacle");
      return std::nullopt;
    };
    if (auto e = cell_ok("start", v.start)) return e;
    if (auto e = cell_ok("goal", v.goal)) return e;
    if (!s.map.reachable({v.start.row, v.start.col}, {v.goal.row, v.goal.col}))
      return bad(field + ".goal", cell_text(v.goal) + " cannot be reached from " + cell_text(v.start));
    if (!(std::isfinite(v.launch_s) && v.launch_s >= 0)) return bad(field + ".launch_s", "must be finite and >= 0, got " + std::to_string(v.launch_s));
    for (uint32_t j = 0; j < i; ++j) {
      const hexnav_msg_FleetMember& o = r.fleet._buffer[j];
      if (o.vehicle_id == v.vehicle_id)
        return bad(field + ".vehicle_id", std::to_string(v.vehicle_id) + " is fleet[" + std::to_string(j) + "]'s too");
      if (o.start.row == v.start.row && o.start.col == v.start.col)
        return bad(field + ".start", cell_text(v.start) + " is fleet[" + std::to_string(j) + "]'s start too; starts must be distinct cells");
    }
    if (v.vehicle_id == r.vehicle_id) own = i;
  }
  if (own == r.fleet._length) return bad("vehicle_id", std::to_string(r.vehicle_id) + " is not one of the fleet's members");
  const hexnav_msg_FleetMember& v = r.fleet._buffer[own];
  if (v.start.row != r.start.row || v.start.col != r.start.col || v.goal.row != r.goal.row || v.goal.col != r.goal.col)
    return bad("fleet[" + std::to_string(own) + "]", "vehicle " + std::to_string(v.vehicle_id) + "'s start and goal " + cell_text(v.start) +
                                                          " -> " + cell_text(v.goal) + " differ from the request's " + cell_text(r.start) +
                                                          " -> " + cell_text(r.goal));
  return std::nullopt;
}

Result<Scenario> scenario_of_request(const hexnav_msg_MissionRequest& r) {
  const std::string who = describe(r);
  if (r.mission_id == 0) return Error{who, "mission_id must be > 0"};
  const std::string source = r.source && *r.source ? r.source : who;
  const auto bad = [&](const std::string& field, const std::string& what) { return Error{who + "." + field, what}; };
  // Enums off the wire may hold any value: read them as integers (a load of an out-of-range
  // enum is undefined behaviour).
  const auto wire = [](const auto& e) {
    std::int32_t v = 0;
    std::memcpy(&v, &e, sizeof v);
    return v;
  };
  static_assert(sizeof(hexnav_msg_GridLayout) == sizeof(std::int32_t) && sizeof(hexnav_msg_Distribution) == sizeof(std::int32_t));
  if (wire(r.layout) != hexnav_msg_LAYOUT_HEX && wire(r.layout) != hexnav_msg_LAYOUT_SQUARE8)
    return bad("layout", "unknown layout " + std::to_string(wire(r.layout)));
  if (r.rows < 2 || r.rows > 4096) return bad("rows", "must be in 2..4096, got " + std::to_string(r.rows));
  if (r.cols < 2 || r.cols > 4096) return bad("cols", "must be in 2..4096, got " + std::to_string(r.cols));
  if (!std::isfinite(r.spacing_m) || r.spacing_m <= 0) return bad("spacing_m", "must be finite and > 0");
  if (!std::isfinite(r.k1) || r.k1 < 0) return bad("k1", "must be finite and >= 0");
  if (!std::isfinite(r.k2) || r.k2 < 0) return bad("k2", "must be finite and >= 0");

  Scenario s;
  s.name = r.name && *r.name ? r.name : "mission-" + std::to_string(r.mission_id);
  s.source = source;
  s.map = Map(Grid(wire(r.layout) == hexnav_msg_LAYOUT_HEX ? Layout::hex : Layout::square8, r.rows, r.cols, r.spacing_m));
  const Grid& g = s.map.grid();
  for (uint32_t i = 0; i < r.obstacles._length; ++i) {
    const hexnav_msg_Cell c = r.obstacles._buffer[i];
    if (!g.contains({c.row, c.col}))
      return bad("obstacles[" + std::to_string(i) + "]", cell_text(c) + " is off the " + std::to_string(r.rows) + "x" + std::to_string(r.cols) + " grid");
    s.map.set_obstacle({c.row, c.col});
  }
  const auto endpoint = [&](const char* name, hexnav_msg_Cell c, Cell& out) -> std::optional<Error> {
    if (!g.contains({c.row, c.col})) return bad(name, cell_text(c) + " is off the grid");
    if (!s.map.is_free({c.row, c.col})) return bad(name, cell_text(c) + " is an obstacle");
    out = {c.row, c.col};
    return std::nullopt;
  };
  if (auto e = endpoint("start", r.start, s.start)) return *e;
  if (auto e = endpoint("goal", r.goal, s.goal)) return *e;
  if (!s.map.reachable(s.start, s.goal)) return bad("goal", cell_text(r.goal) + " cannot be reached from the start");
  s.weights = {r.k1, r.k2};
  const std::regex name_re("[A-Za-z0-9_.-]+");
  for (uint32_t i = 0; i < r.threats._length; ++i) {
    const hexnav_msg_ThreatZoneSpec& t = r.threats._buffer[i];
    const std::string field = "threats[" + std::to_string(i) + "]";
    if (!std::regex_match(t.name, name_re)) return bad(field + ".name", "must be [A-Za-z0-9_.-]+");
    if (!std::isfinite(t.center_m.x_m) || !std::isfinite(t.center_m.y_m)) return bad(field + ".center_m", "must be finite");
    if (!std::isfinite(t.radius_m) || t.radius_m <= 0) return bad(field + ".radius_m", "must be finite and > 0");
    const std::int32_t dist_code = wire(t.dist);
    if (dist_code < hexnav_msg_DIST_CONSTANT || dist_code > hexnav_msg_DIST_LOGNORMAL)
      return bad(field + ".dist", "unknown distribution " + std::to_string(dist_code));
    const int n = param_count(static_cast<hexnav_msg_Distribution>(dist_code));
    DistKind kind = DistKind::constant;
    switch (static_cast<hexnav_msg_Distribution>(dist_code)) {
      case hexnav_msg_DIST_LINEAR: kind = DistKind::linear; break;
      case hexnav_msg_DIST_ZIGZAG: kind = DistKind::zigzag; break;
      case hexnav_msg_DIST_NORMAL: kind = DistKind::normal; break;
      case hexnav_msg_DIST_LOGNORMAL: kind = DistKind::lognormal; break;
      default: break;
    }
    auto dist = UncertainDistribution::make(kind, std::span<const double>(t.params, static_cast<std::size_t>(n)));
    if (!dist) return bad(field + ".params", dist.error().what);
    s.threats.push_back({t.name, {t.center_m.x_m, t.center_m.y_m}, t.radius_m, *dist});
  }
  for (uint32_t i = 0; i < r.uav._length; ++i) {
    const hexnav_msg_UavParam& u = r.uav._buffer[i];
    if (!std::isfinite(u.value)) return bad("uav[" + std::to_string(i) + "].value", std::string(u.name) + " must be finite");
    s.uav.push_back({u.name, u.value, 0});
  }
  if (!(std::isfinite(r.separation_m) && r.separation_m > 0))
    return bad("separation_m", "must be finite and > 0 (m; 150 is the scenarios' default), got " + std::to_string(r.separation_m));
  s.separation_m = r.separation_m;
  if (auto e = check_fleet(r, s, bad)) return *e;
  return s;
}

}  // namespace

std::vector<FleetVehicle> fleet_of(const hexnav_msg_MissionRequest& r) {
  std::vector<FleetVehicle> out;
  out.reserve(r.fleet._length);
  for (uint32_t i = 0; i < r.fleet._length; ++i) {
    const hexnav_msg_FleetMember& v = r.fleet._buffer[i];
    FleetVehicle f;
    f.id = static_cast<int>(v.vehicle_id);
    f.start = {v.start.row, v.start.col};
    f.goal = {v.goal.row, v.goal.col};
    f.launch_s = v.launch_s;
    out.push_back(f);
  }
  return out;
}

}  // namespace hexnav::dds
