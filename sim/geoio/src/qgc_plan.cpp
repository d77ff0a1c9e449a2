// QGroundControl plan files in and out (docs/scenarios.md#qgroundcontrol-plans). The format is
// QGroundControl's "Plan" file, version 1: {fileType, version, groundStation, mission: {version 2,
// plannedHomePosition [lat, lon, alt], items [...]}, geoFence: {version 2, polygons [{inclusion,
// polygon [[lat, lon], ...]}], circles [{inclusion, circle: {center [lat, lon], radius}}]},
// rallyPoints: {version 2, points [[lat, lon, alt], ...]}}.
#include "hexnav/geoio/qgc_plan.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "hexnav/common/fence.hpp"
#include "hexnav/common/geodetic.hpp"
#include "hexnav/common/uncertain.hpp"

namespace hexnav::geoio {
namespace {

using Json = nlohmann::json;

constexpr int kCmdWaypoint = 16;

// The first problem found, with its JSON path; caught in import_qgc_plan only.
struct PlanFailure {
  std::string path;
  std::string what;
};

[[noreturn]] void fail(std::string path, std::string what) { throw PlanFailure{std::move(path), std::move(what)}; }

std::string kind_of(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "a list of " + std::to_string(j.size());
    case Json::value_t::object: return "an object";
    case Json::value_t::discarded: return "nothing";
    default: return j.dump();
  }
}

// A JSON value with its path from the document root ("mission.items[3].params").
struct Node {
  const Json& j;
  std::string path;

  Node at(std::string_view key) const {
    const std::string p = path.empty() ? std::string(key) : path + "." + std::string(key);
    if (!j.is_object()) fail(path.empty() ? "(the file)" : path, "must be an object, got " + kind_of(j));
    const auto it = j.find(key);
    if (it == j.end()) fail(p, "is missing");
    return {*it, p};
  }
  std::optional<Node> find(std::string_view key) const {
    if (!j.is_object()) fail(path.empty() ? "(the file)" : path, "must be an object, got " + kind_of(j));
    const auto it = j.find(key);
    if (it == j.end()) return std::nullopt;
    return Node{*it, path.empty() ? std::string(key) : path + "." + std::string(key)};
  }
  Node operator[](std::size_t i) const { return {j[i], path + "[" + std::to_string(i) + "]"}; }
  const Json& list(std::string_view what) const {
    if (!j.is_array()) fail(path, "must be a list of " + std::string(what) + ", got " + kind_of(j));
    return j;
  }
  double number(std::string_view what) const {
    if (!j.is_number()) fail(path, "must be " + std::string(what) + ", got " + kind_of(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    return v;
  }
  bool boolean() const {
    if (!j.is_boolean()) fail(path, "must be true or false, got " + kind_of(j));
    return j.get<bool>();
  }
};

struct LatLon {
  double lat, lon;
};

LatLon read_lat_lon(const Node& n, std::size_t min_size) {
  const Json& a = n.list("numbers [latitude, longitude, ...]");
  if (a.size() < min_size) fail(n.path, "must hold at least " + std::to_string(min_size) + " numbers [latitude, longitude, ...], got " + kind_of(a));
  const double lat = n[0].number("a latitude in degrees");
  const double lon = n[1].number("a longitude in degrees");
  if (lat < -90.0 || lat > 90.0) fail(n.path + "[0]", fmt::format("latitude {} is beyond +-90 degrees", lat));
  if (lon < -180.0 || lon > 180.0) fail(n.path + "[1]", fmt::format("longitude {} is beyond +-180 degrees", lon));
  return {lat, lon};
}

std::string command_name(int c) {
  static const std::map<int, const char*> names{
      {16, "waypoint"},           {17, "loiter"},          {18, "loiter (turns)"},       {19, "loiter (time)"},
      {20, "return to launch"},   {21, "land"},            {22, "takeoff"},              {31, "loiter to altitude"},
      {84, "VTOL takeoff"},       {85, "VTOL land"},       {93, "delay"},                {112, "condition delay"},
      {177, "jump"},              {178, "change speed"},   {183, "set servo"},           {189, "land start"},
      {195, "region of interest"}, {201, "region of interest"}, {203, "camera control"}, {205, "mount control"},
      {206, "camera trigger distance"}, {530, "camera mode"}, {2000, "image capture start"}, {2001, "image capture stop"},
      {2500, "video start"},      {2501, "video stop"},    {3000, "VTOL transition"}};
  const auto it = names.find(c);
  return it == names.end() ? "command " + std::to_string(c) : std::string(it->second) + " (command " + std::to_string(c) + ")";
}

struct Extent {
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  void add(Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
};

struct RawFence {
  Fence fence;        // in east-north metres at the home position (no at_m yet)
  std::string path;
};

struct RawThreat {
  ThreatZone zone;  // centre in east-north metres
  std::string path;
};

PlanImport import_plan(const Json& doc, const PlanImportOptions& o) {
  const Node root{doc, ""};
  if (!doc.is_object()) fail("(the file)", "must be a JSON object (a QGroundControl plan), got " + kind_of(doc));
  const Node ft = root.at("fileType");
  if (!ft.j.is_string() || ft.j.get<std::string>() != "Plan") fail(ft.path, "must be \"Plan\" (a QGroundControl plan file), got " + ft.j.dump());
  const Node ver = root.at("version");
  if (!ver.j.is_number_integer() || ver.j.get<long long>() != 1) fail(ver.path, "must be 1 (the plan format hexnav reads), got " + ver.j.dump());

  PlanImport out;
  const Node mission = root.at("mission");
  const Node home_n = mission.at("plannedHomePosition");
  const LatLon home = read_lat_lon(home_n, 3);
  const double home_alt = home_n[2].number("an altitude in metres (AMSL)");

  GeoOrigin origin;
  origin.point = {home.lat, home.lon, home_alt};
  const GeoFrame enu(origin);  // at_m 0: east-north metres at home
  const auto to_enu = [&](LatLon p) { return enu.to_map(p.lat, p.lon); };

  // The goal: the last waypoint; every other item is named as unused.
  const Node items = mission.at("items");
  const Json& item_list = items.list("mission items");
  std::optional<std::size_t> goal_index;
  for (std::size_t i = 0; i < item_list.size(); ++i) {
    const Node item = items[i];
    const Node type = item.at("type");
    if (!type.j.is_string()) fail(type.path, "must be \"SimpleItem\" or \"ComplexItem\", got " + kind_of(type.j));
    if (type.j.get<std::string>() != "SimpleItem") continue;
    const Node cmd = item.at("command");
    if (!cmd.j.is_number_integer()) fail(cmd.path, "must be a MAVLink command number, got " + kind_of(cmd.j));
    if (cmd.j.get<int>() == kCmdWaypoint) goal_index = i;
  }
  if (!goal_index) fail(items.path, "has no waypoint (a SimpleItem with command 16): its last one is the goal");
  double flight_alt = GeoOrigin::kDefaultFlightAltM;
  LatLon goal{};
  for (std::size_t i = 0; i < item_list.size(); ++i) {
    const Node item = items[i];
    const std::string type = item.at("type").j.get<std::string>();
    if (type != "SimpleItem") {
      const auto complex = item.find("complexItemType");
      const std::string what = complex && complex->j.is_string() ? complex->j.get<std::string>() : type;
      out.unused.push_back(item.path + " " + what + " (ComplexItem)");
      continue;
    }
    const int cmd = item.at("command").j.get<int>();
    if (i != *goal_index) {
      out.unused.push_back(item.path + " " + command_name(cmd));
      continue;
    }
    const Node params = item.at("params");
    const Json& p = params.list("7 command parameters");
    if (p.size() != 7) fail(params.path, "must be a list of 7 command parameters, got " + kind_of(p));
    const double lat = params[4].number("the waypoint's latitude in degrees");
    const double lon = params[5].number("the waypoint's longitude in degrees");
    if (lat < -90.0 || lat > 90.0) fail(params.path + "[4]", fmt::format("latitude {} is beyond +-90 degrees", lat));
    if (lon < -180.0 || lon > 180.0) fail(params.path + "[5]", fmt::format("longitude {} is beyond +-180 degrees", lon));
    goal = {lat, lon};
    if (params[6].j.is_number()) {
      const double alt = params[6].number("an altitude in metres");
      const auto frame = item.find("frame");
      const bool amsl = frame && frame->j.is_number_integer() && frame->j.get<int>() == 0;  // MAV_FRAME_GLOBAL
      flight_alt = std::max(0.0, amsl ? alt - home_alt : alt);
    }
  }

  // Fences.
  std::vector<RawFence> fences;
  std::vector<RawThreat> threats;
  std::optional<std::size_t> inclusion;
  if (const auto gf = root.find("geoFence")) {
    if (const auto polys = gf->find("polygons")) {
      const Json& list = polys->list("fence polygons");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Node poly = (*polys)[i];
        const bool incl = poly.at("inclusion").boolean();
        const Node pts = poly.at("polygon");
        const Json& pl = pts.list("[latitude, longitude] corners");
        if (pl.size() < 3) fail(pts.path, "must have at least 3 corners, got " + std::to_string(pl.size()));
        Fence f;
        f.inclusion = incl;
        for (std::size_t k = 0; k < pl.size(); ++k) f.ring_m.push_back(to_enu(read_lat_lon(pts[k], 2)));
        // QGroundControl lists the corners once; close the ring (unless the file did).
        if (!(f.ring_m.front() == f.ring_m.back())) f.ring_m.push_back(f.ring_m.front());
        if (const Result<void> ok = check_ring(f.ring_m); !ok.ok()) fail(pts.path, ok.error().what);
        if (incl) {
          if (inclusion) fail(poly.path, "is a second inclusion polygon (the first is geoFence.polygons[" + std::to_string(*inclusion) +
                                             "]); hexnav takes one flight area");
          inclusion = fences.size();
        }
        fences.push_back({std::move(f), poly.path});
      }
    }
    if (const auto circles = gf->find("circles")) {
      const Json& list = circles->list("fence circles");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Node c = (*circles)[i];
        const bool incl = c.at("inclusion").boolean();
        const Node circle = c.at("circle");
        const Vec2 centre = to_enu(read_lat_lon(circle.at("center"), 2));
        const Node rn = circle.at("radius");
        const double radius = rn.number("a radius in metres");
        if (radius <= 0.0) fail(rn.path, fmt::format("must be > 0 metres, got {}", radius));
        if (incl) {
          out.unused.push_back(c.path + " inclusion circle (hexnav's flight area is the inclusion polygon)");
          continue;
        }
        if (const auto t = c.find("hexnavThreat")) {
          // A threat zone hexnav exported (to_qgc_plan): read back as the threat, not an obstacle.
          const Node name = t->at("name");
          if (!name.j.is_string() || name.j.get<std::string>().empty()) fail(name.path, "must be a non-empty name");
          const Node dist = t->at("cost_per_km").at("dist");
          const auto kind = dist.j.is_string() ? dist_kind_from_string(dist.j.get<std::string>()) : std::nullopt;
          if (!kind) fail(dist.path, "must be linear, zigzag, normal, lognormal or constant, got " + dist.j.dump());
          const Node params = t->at("cost_per_km").at("params");
          std::vector<double> pv;
          for (std::size_t k = 0; k < params.list("numbers").size(); ++k) pv.push_back(params[k].number("a number"));
          auto d = UncertainDistribution::make(*kind, pv);
          if (!d) fail(params.path, d.error().to_string());
          threats.push_back({ThreatZone{name.j.get<std::string>(), centre, radius, *d}, c.path});
          continue;
        }
        Fence f;
        f.shape = Fence::Shape::circle;
        f.center_m = centre;
        f.radius_m = radius;
        fences.push_back({f, c.path});
      }
    }
  }
  if (const auto rally = root.find("rallyPoints")) {
    if (const auto pts = rally->find("points"); pts && pts->j.is_array() && !pts->j.empty()) {
      out.unused.push_back(pts->path + " (" + std::to_string(pts->j.size()) + " rally point" + (pts->j.size() == 1 ? "" : "s") + ")");
    }
  }

  // The grid: over the flight area, or else over home, goal and every fence, one cell more each side.
  const Vec2 home_m{0.0, 0.0};
  const Vec2 goal_m = to_enu(goal);
  Extent ext;
  ext.add(home_m);
  ext.add(goal_m);
  for (const RawFence& rf : fences) {
    if (inclusion && &rf != &fences[*inclusion]) continue;
    if (rf.fence.shape == Fence::Shape::circle) {
      ext.add(rf.fence.center_m - Vec2{rf.fence.radius_m, rf.fence.radius_m});
      ext.add(rf.fence.center_m + Vec2{rf.fence.radius_m, rf.fence.radius_m});
    } else {
      for (Vec2 p : rf.fence.ring_m) ext.add(p);
    }
  }
  const double s = o.spacing_m;
  const double pitch = o.layout == Layout::hex ? s * std::sqrt(3.0) / 2.0 : s;
  const Vec2 lo = ext.lo - Vec2{s, pitch};
  const Vec2 hi = ext.hi + Vec2{s, pitch};
  const double cols_f = std::ceil((hi.x - lo.x) / s) + 1.0;
  const double rows_f = std::ceil((hi.y - lo.y) / pitch) + 1.0;
  if (cols_f > 4096.0 || rows_f > 4096.0) {
    fail("(the grid)", fmt::format("--spacing {} m makes a {:.0f} x {:.0f} grid over the plan's {:.0f} x {:.0f} m; the most is 4096 a side: "
                                   "give a larger --spacing", s, rows_f, cols_f, ext.hi.x - ext.lo.x, ext.hi.y - ext.lo.y));
  }
  const int rows = std::max(2, static_cast<int>(rows_f));
  const int cols = std::max(2, static_cast<int>(cols_f));
  origin.at_m = Vec2{0.0, 0.0} - lo;  // cell (0, 0)'s centre at `lo`
  origin.flight_alt_m = flight_alt;

  Scenario& sc = out.scenario;
  sc.name = o.name;
  sc.source = "<import>";
  sc.map = Map(Grid(o.layout, rows, cols, s));
  sc.origin = origin;
  const Grid& grid = sc.map.grid();
  // Fences in scenario order (flight area first), blocking their cells.
  std::vector<std::size_t> order;
  if (inclusion) order.push_back(*inclusion);
  for (std::size_t i = 0; i < fences.size(); ++i) {
    if (!inclusion || i != *inclusion) order.push_back(i);
  }
  for (std::size_t i : order) {
    Fence f = fences[i].fence;
    for (Vec2& p : f.ring_m) p = p + origin.at_m;
    f.center_m = f.center_m + origin.at_m;
    const std::vector<Cell> blocked = blocked_cells(grid, f);
    if (!f.inclusion && blocked.empty()) fail(fences[i].path, "lies outside the grid: it blocks no cell");
    for (Cell c : blocked) sc.map.set_obstacle(c);
    sc.fences.push_back(std::move(f));
  }
  // The executive's distances sized to the grid (docs/scenarios.md#qgroundcontrol-plans): its
  // defaults suit kilometre cells; a plan's area is often a few hundred metres a cell.
  double speed = 50.0;  // the executive's default v_max_mps
  if (const auto cs = mission.find("cruiseSpeed"); cs && cs->j.is_number()) {
    const double v = cs->number("a speed in m/s");
    if (v <= 0.0 || v > 200.0) fail(cs->path, fmt::format("must be in (0, 200] m/s, got {}", v));
    speed = v;
    sc.uav.push_back({"v_max_mps", v, 0});
  }
  const double omega_degps = std::clamp(6.0 * speed / s * 180.0 / std::numbers::pi, 20.0, 180.0);
  sc.uav.push_back({"omega_max_degps", std::round(omega_degps), 0});
  sc.uav.push_back({"safety_radius_m", std::min(100.0, 0.25 * s), 0});
  sc.uav.push_back({"clearance_cap_m", std::min(300.0, 0.75 * s), 0});
  sc.uav.push_back({"acceptance_radius_m", std::min(200.0, 0.5 * s), 0});
  for (RawThreat& t : threats) {
    t.zone.center_m = t.zone.center_m + origin.at_m;
    sc.threats.push_back(std::move(t.zone));
  }
  const auto cell_of = [&](Vec2 p, const std::string& path, const char* what) {
    const std::optional<Cell> c = grid.cell_at(p + origin.at_m);
    if (!c) fail(path, std::string(what) + " lies off the grid");
    if (!sc.map.is_free(*c)) {
      fail(path, std::string(what) + " lies in cell " + to_string(*c) +
                     ", which a fence blocks (inside an exclusion fence, or not wholly inside the flight area at --spacing " +
                     fmt::format("{}", s) + " m)");
    }
    return *c;
  };
  sc.start = cell_of(home_m, home_n.path, "the planned home position (the start)");
  const std::string goal_path = items.path + "[" + std::to_string(*goal_index) + "].params";
  sc.goal = cell_of(goal_m, goal_path, "the last waypoint (the goal)");
  if (sc.start == sc.goal) fail(goal_path, "the last waypoint (the goal) lies in the start's cell " + to_string(sc.start) + ": give a smaller --spacing");
  if (!sc.map.reachable(sc.start, sc.goal)) {
    fail(goal_path, "the last waypoint (the goal) cannot be reached from the planned home position over free cells at --spacing " +
                        fmt::format("{}", s) + " m (the fences close the way; a smaller --spacing may open it)");
  }
  return out;
}

}  // namespace

Result<PlanImport> import_qgc_plan(std::string_view json_text, std::string_view source, const PlanImportOptions& options) {
  const std::string src(source);
  Json doc;
  try {
    doc = Json::parse(json_text.begin(), json_text.end());
  } catch (const Json::parse_error& e) {
    return Error{src, std::string("not valid JSON: ") + e.what()};
  }
  try {
    PlanImport p = import_plan(doc, options);
    // The scenario as a file would give it (names, every rule of the format): written and read back.
    Result<Scenario> again = parse_scenario(to_yaml(p.scenario), src + " (imported)");
    if (!again) return Error{src, "the imported scenario is not valid: " + again.error().to_string()};
    again->source = src;
    p.scenario = std::move(*again);
    return p;
  } catch (const PlanFailure& f) {
    return Error{src + ": " + f.path, f.what};
  } catch (const Json::exception& e) {  // a type the checks above did not foresee
    return Error{src, std::string("unexpected JSON: ") + e.what()};
  }
}

std::string unused_text(const std::vector<std::string>& unused) {
  if (unused.empty()) return "";
  std::string out = "not used: ";
  for (std::size_t i = 0; i < unused.size(); ++i) out += (i ? ", " : "") + unused[i];
  return out;
}

std::string to_qgc_plan(const Scenario& s, const std::vector<Cell>& key_nodes) {
  using OJson = nlohmann::ordered_json;
  const GeoFrame frame(*s.origin);
  const Grid& grid = s.map.grid();
  const GeoOrigin& o = *s.origin;
  const bool origin_in_start = grid.cell_at(o.at_m) == std::optional<Cell>(s.start);
  const GeoPoint home = origin_in_start ? o.point : frame.to_geo(grid.center(s.start));
  const auto lat_lon = [&](Vec2 p) {
    const GeoPoint g = frame.to_geo(p);
    return OJson::array({g.lat_deg, g.lon_deg});
  };
  OJson items = OJson::array();
  int jump = 1;
  for (std::size_t i = 1; i < key_nodes.size(); ++i) {
    const GeoPoint g = frame.to_geo(grid.center(key_nodes[i]));
    items.push_back({{"AMSLAltAboveTerrain", nullptr}, {"Altitude", o.flight_alt_m}, {"AltitudeMode", 1},
                     {"autoContinue", true}, {"command", kCmdWaypoint}, {"doJumpId", jump++}, {"frame", 3},
                     {"params", {0, 0, 0, nullptr, g.lat_deg, g.lon_deg, o.flight_alt_m}}, {"type", "SimpleItem"}});
  }
  OJson polygons = OJson::array();
  OJson circles = OJson::array();
  for (const Fence& f : s.fences) {
    if (f.shape == Fence::Shape::circle) {
      circles.push_back({{"circle", {{"center", lat_lon(f.center_m)}, {"radius", f.radius_m}}}, {"inclusion", f.inclusion}, {"version", 1}});
      continue;
    }
    OJson ring = OJson::array();
    for (std::size_t k = 0; k + 1 < f.ring_m.size(); ++k) ring.push_back(lat_lon(f.ring_m[k]));  // QGC lists each corner once
    polygons.push_back({{"inclusion", f.inclusion}, {"polygon", ring}, {"version", 1}});
  }
  for (const ThreatZone& z : s.threats) {
    OJson params = OJson::array();
    for (double p : z.cost_per_km.params()) params.push_back(p);
    circles.push_back({{"circle", {{"center", lat_lon(z.center_m)}, {"radius", z.radius_m}}},
                       {"hexnavThreat", {{"name", z.name}, {"cost_per_km", {{"dist", std::string(to_string(z.cost_per_km.kind()))}, {"params", params}}}}},
                       {"inclusion", false},
                       {"version", 1}});
  }
  OJson doc = {{"fileType", "Plan"},
               {"geoFence", {{"circles", circles}, {"polygons", polygons}, {"version", 2}}},
               {"groundStation", "hexnav"},
               {"mission",
                {{"cruiseSpeed", 15}, {"firmwareType", 12}, {"globalPlanAltitudeMode", 1}, {"hoverSpeed", 5}, {"items", items},
                 {"plannedHomePosition", {home.lat_deg, home.lon_deg, home.alt_m}}, {"vehicleType", 2}, {"version", 2}}},
               {"rallyPoints", {{"points", OJson::array()}, {"version", 2}}},
               {"version", 1}};
  return doc.dump(4) + "\n";
}

}  // namespace hexnav::geoio
