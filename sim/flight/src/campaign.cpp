#include "hexnav/flight/campaign.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <sstream>

#include "hexnav/common/path.hpp"
#include "hexnav/common/rng.hpp"

namespace hexnav::flight {

namespace {

// Distance from p to the polygon (counter-clockwise corners), 0 inside.
double distance_to_polygon(const std::array<Vec2, 6>& corners, int n, Vec2 p) {
  bool inside = true;
  double best = 1e300;
  for (int i = 0; i < n; ++i) {
    const Vec2 a = corners[static_cast<std::size_t>(i)];
    const Vec2 ab = corners[static_cast<std::size_t>((i + 1) % n)] - a;
    if (ab.cross(p - a) < 0) inside = false;
    const double t = std::clamp((p - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
    best = std::min(best, distance(p, a + ab * t));
  }
  return inside ? 0.0 : best;
}

// Distance from p to the nearest obstacle cell or off-grid cell whose polygon could lie within
// one cell of p (the 3 x 3 offset block around p's cell holds every cell touching its own).
double terrain_distance(const Map& map, Vec2 p) {
  const Grid& g = map.grid();
  const auto c = g.cell_at(p);
  if (!c || !map.is_free(*c)) return 0.0;
  double best = 1e300;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const Cell n{c->row + dr, c->col + dc};
      if (g.contains(n) && map.is_free(n)) continue;
      best = std::min(best, distance_to_polygon(g.corners(n), g.corner_count(), p));
    }
  }
  return best;
}

}  // namespace

bool safe_route_exists(const Map& map, Vec2 from, Vec2 to, std::span<const Disk> disks, double margin_m,
                       double step_m, double terrain_margin_m) {
  const Grid& g = map.grid();
  // Terrain keeps terrain_margin_m, or the start's distance when it is already closer (it may leave).
  const double terrain_keep =
      terrain_margin_m > 0.0 ? std::min(terrain_margin_m, terrain_distance(map, from) - 1e-6) : 0.0;
  // The raster covers the grid's cells' bounding box, with one step of slack.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int i = 0; i < g.cell_count(); ++i) {
    const Vec2 c = g.center(g.cell(i));
    x0 = std::min(x0, c.x), y0 = std::min(y0, c.y), x1 = std::max(x1, c.x), y1 = std::max(y1, c.y);
  }
  const double pad = g.spacing_m();
  x0 -= pad, y0 -= pad, x1 += pad, y1 += pad;
  const int nx = static_cast<int>(std::ceil((x1 - x0) / step_m)) + 1;
  const int ny = static_cast<int>(std::ceil((y1 - y0) / step_m)) + 1;
  std::vector<double> keep(disks.size());
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const double full = disks[k].radius_m + margin_m;
    const double d = distance(from, disks[k].center_m);
    keep[k] = d < full ? d - 1e-6 : full;
  }
  const auto free_at = [&](Vec2 p) {
    const auto c = g.cell_at(p);
    if (!c || !map.is_free(*c)) return false;
    if (terrain_keep > 0.0 && terrain_distance(map, p) < terrain_keep) return false;
    for (std::size_t k = 0; k < disks.size(); ++k) {
      if (distance(p, disks[k].center_m) < keep[k]) return false;
    }
    return true;
  };
  // The goal must be reachable by one straight step from a raster point, as the start is.
  for (std::size_t k = 0; k < disks.size(); ++k) {
    if (distance(to, disks[k].center_m) < keep[k]) return false;
  }
  const auto point = [&](int ix, int iy) { return Vec2{x0 + ix * step_m, y0 + iy * step_m}; };
  const auto nearest = [&](Vec2 p) {
    return std::pair{std::clamp(static_cast<int>(std::lround((p.x - x0) / step_m)), 0, nx - 1),
                     std::clamp(static_cast<int>(std::lround((p.y - y0) / step_m)), 0, ny - 1)};
  };
  std::vector<std::uint8_t> state(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);  // 0 unknown, 1 free, 2 blocked, 3 seen
  const auto at = [&](int ix, int iy) -> std::uint8_t& { return state[static_cast<std::size_t>(iy) * nx + ix]; };
  const auto passable = [&](int ix, int iy) {
    std::uint8_t& s = at(ix, iy);
    if (s == 0) s = free_at(point(ix, iy)) ? 1 : 2;
    return s == 1;
  };
  const auto [sx, sy] = nearest(from);
  const auto [gx, gy] = nearest(to);
  if (!passable(sx, sy) || !passable(gx, gy)) return false;
  std::deque<std::pair<int, int>> open{{sx, sy}};
  at(sx, sy) = 3;
  while (!open.empty()) {
    const auto [x, y] = open.front();
    open.pop_front();
    if (x == gx && y == gy) return true;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int ax = x + dx, ay = y + dy;
        if ((dx == 0 && dy == 0) || ax < 0 || ay < 0 || ax >= nx || ay >= ny) continue;
        // A diagonal step needs both orthogonal points free, so it cuts no corner.
        if (dx != 0 && dy != 0 && (!passable(x + dx, y) || !passable(x, y + dy))) continue;
        if (!passable(ax, ay)) continue;
        at(ax, ay) = 3;
        open.emplace_back(ax, ay);
      }
    }
  }
  return false;
}

Result<CampaignMap> prepare_campaign_map(const Scenario& scenario, const Planner& planner) {
  CampaignMap m;
  m.scenario = scenario;
  m.scenario.popups.clear();
  const auto c = executive::ExecutiveConfig::from_overrides(scenario.uav, scenario.source);
  if (!c.ok()) return c.error();
  m.options.exec = *c;
  m.options.seed = 1;
  const Result<FlightResult> r = fly(m.scenario, m.options, planner);
  if (!r.ok()) return r.error();
  if (!r->reached) return Error{scenario.source, "the campaign's base flight did not reach the goal: " + r->end_reason};
  m.route = path_points(scenario.map.grid(), r->global_path);
  for (std::size_t i = 1; i < m.route.size(); ++i) m.route_m += distance(m.route[i - 1], m.route[i]);
  m.nominal_speed_mps = m.route_m / r->total_time_s;
  return m;
}

namespace {

// The point at arc length s along the route and the route's unit direction there.
std::pair<Vec2, Vec2> along(const std::vector<Vec2>& route, double s) {
  for (std::size_t i = 1; i < route.size(); ++i) {
    const double len = distance(route[i - 1], route[i]);
    if (s <= len || i + 1 == route.size()) {
      const Vec2 dir = (route[i] - route[i - 1]) * (1.0 / len);
      return {route[i - 1] + dir * std::min(s, len), dir};
    }
    s -= len;
  }
  return {route.front(), Vec2{1.0, 0.0}};
}

}  // namespace

Scenario campaign_mission(const CampaignMap& map, const CampaignParams& params, std::uint64_t seed) {
  Scenario s = map.scenario;
  s.name += "-campaign-" + std::to_string(seed);
  Rng rng(seed * 0x9E3779B97F4A7C15ull + 17);
  const int count = 1 + rng.below(params.max_popups);
  const Grid& g = s.map.grid();
  const Vec2 start = g.center(s.start);
  const Vec2 goal = g.center(s.goal);
  const double clear = map.options.exec.idwa.safety_radius_m + 300.0;
  for (int k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const double sv = rng.uniform(0.0, std::max(0.0, map.route_m - params.ahead_min_m));
      const double sc = sv + rng.uniform(params.ahead_min_m, params.ahead_max_m);
      const double lateral = rng.uniform(-params.lateral_max_m, params.lateral_max_m);
      const double r = rng.uniform(params.radius_min_m, params.radius_max_m);
      if (sc > map.route_m) continue;
      const auto [p, dir] = along(map.route, sc);
      const Vec2 c = p + Vec2{-dir.y, dir.x} * lateral;
      if (distance(c, goal) < r + clear || distance(c, start) < r + clear) continue;
      s.popups.push_back({"popup-" + std::to_string(k + 1), c, r, sv / map.nominal_speed_mps});
      break;
    }
  }
  return s;
}

MissionOutcome run_campaign_mission(const CampaignMap& map, const Scenario& mission, std::uint64_t seed,
                                    const Planner& planner, FlightResult* flight) {
  MissionOutcome o;
  o.map = map.scenario.name;
  o.seed = seed;
  o.popups = static_cast<int>(mission.popups.size());
  const Result<FlightResult> r = fly(mission, map.options, planner);
  if (!r.ok()) {
    o.end_reason = "error: " + r.error().what;
    return o;
  }
  if (flight != nullptr) *flight = *r;
  o.reached = r->reached;
  o.end_reason = r->end_reason;
  o.violations = r->violations;
  o.replans = r->replans;
  o.time_s = r->total_time_s;
  // Inside a pop-up's disk after the time the scenario gives it, whether it had appeared or not.
  const double dt = map.options.exec.idwa.control_period_s;
  for (std::size_t i = 0; i < mission.popups.size(); ++i) {
    const Popup& p = mission.popups[i];
    if (r->popups[i].deferred) ++o.deferred;
    bool inside = false;
    for (const Sample& smp : r->samples) {
      if (smp.t_s + 1e-9 < p.appear_s) continue;
      const double depth = p.radius_m - distance(smp.state.position_m, p.center_m);
      if (depth <= 0.0) continue;
      inside = true;
      o.incursion_depth_m = std::max(o.incursion_depth_m, depth);
      o.incursion_time_s += dt;
    }
    if (inside) ++o.incursions;
  }
  if (!r->reached) {
    o.held = true;
    // The world at the hold: the pop-ups that had appeared when the last replan failed.
    double t_hold = r->total_time_s;
    for (const ReplanEvent& e : r->replan_events) {
      if (!e.ok) t_hold = e.t_s;
    }
    Vec2 where = r->samples.back().state.position_m;
    for (const Sample& smp : r->samples) {
      if (smp.t_s <= t_hold) where = smp.state.position_m;
    }
    std::vector<Disk> disks;
    for (const PopupEvent& e : r->popups) {
      if (e.appeared_s >= 0 && e.appeared_s <= t_hold + 1e-9) {
        const Popup& p = mission.popups[static_cast<std::size_t>(&e - r->popups.data())];
        disks.push_back({p.center_m, p.radius_m});
      }
    }
    const double safety = map.options.exec.idwa.safety_radius_m;
    const Vec2 goal = mission.map.grid().center(mission.goal);
    o.false_dead_end = safe_route_exists(mission.map, where, goal, disks, safety);
    o.false_dead_end_strict = o.false_dead_end && safe_route_exists(mission.map, where, goal, disks, safety, 50.0, safety);
  }
  return o;
}

std::string explain_flight(const Scenario& mission, const FlightResult& r) {
  std::ostringstream s;
  s.precision(6);
  const Grid& g = mission.map.grid();
  for (std::size_t i = 0; i < r.popups.size(); ++i) {
    const Popup& p = mission.popups[i];
    s << "  pop-up " << p.name << " at (" << p.center_m.x << ", " << p.center_m.y << ") r " << p.radius_m
      << " m, appeared " << r.popups[i].appeared_s << " s" << (r.popups[i].incursion ? " (incursion)" : "") << "\n";
  }
  for (const ReplanEvent& e : r.replan_events) {
    const Sample* at = &r.samples.front();
    for (const Sample& smp : r.samples) {
      if (smp.t_s <= e.t_s) at = &smp;
    }
    const VehicleState& v = at->state;
    s << "  replan t " << e.t_s << " s " << executive::to_string(e.reason) << " from (" << v.position_m.x << ", "
      << v.position_m.y << ") heading " << v.heading_rad << " rad, " << v.v_mps << " m/s, " << v.omega_radps
      << " rad/s, clearance " << at->clearance_m << " m" << (at->fallback ? ", IDWA fallback" : "") << ", "
      << (e.from ? to_string(*e.from) : std::string("-")) << ": ";
    if (!e.ok) {
      s << "none, " << e.message << "\n";
      continue;
    }
    if (e.pocket_exit) s << "(pocket exit) ";
    for (const Vec2 k : e.key_nodes_m) {
      const auto c = g.cell_at(k);
      s << (c ? to_string(*c) : std::string("-")) << (k == g.center(c.value_or(Cell{})) ? "" : "@(" + std::to_string(k.x) + ", " + std::to_string(k.y) + ")") << ' ';
    }
    s << "\n";
  }
  s << "  end " << r.end_reason << " at t " << r.total_time_s << " s, (" << r.samples.back().state.position_m.x << ", "
    << r.samples.back().state.position_m.y << ")\n";
  return s.str();
}

std::string campaign_csv_header() {
  return "map,seed,popups,reached,held,false_dead_end,false_dead_end_strict,violations,replans,incursions,incursion_depth_m,"
         "incursion_time_s,deferred,time_s,end_reason\n";
}

std::string campaign_csv_line(const MissionOutcome& o) {
  std::ostringstream s;
  s << o.map << ',' << o.seed << ',' << o.popups << ',' << o.reached << ',' << o.held << ',' << o.false_dead_end << ',' << o.false_dead_end_strict << ','
    << o.violations << ',' << o.replans << ',' << o.incursions << ',' << o.incursion_depth_m << ',' << o.incursion_time_s
    << ',' << o.deferred << ',' << o.time_s << ",\"" << o.end_reason << "\"\n";
  return s.str();
}

}  // namespace hexnav::flight
