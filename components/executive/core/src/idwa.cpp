#include "hexnav/executive/idwa.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include "hexnav/common/param_table.hpp"

namespace hexnav::executive {

namespace {

constexpr double kPi = std::numbers::pi;
// Inside the safety radius (a pop-up appeared close) a rollout may not dip more than this below
// the clearance the vehicle has now (a tangent rollout's chord-minus-sagitta bound dips a
// little below the true clearance), and must end farther out than it starts.
constexpr double kRecoverToleranceM = 1.0;

// Sample count of [lo, hi] at `step`, ends included.
int sample_count(double lo, double hi, double step) {
  if (hi - lo < 1e-9) return 1;
  const int n = static_cast<int>(std::floor((hi - lo) / step + 1e-9)) + 1;
  const double last = lo + (n - 1) * step;
  return last < hi - 1e-9 ? n + 1 : n;
}

double sample_at(double lo, double hi, double step, int k, int n) {
  return k == n - 1 ? hi : lo + k * step;
}

// A candidate ending more than this left of the line of sight to a conflicting vehicle breaks
// the keep-right rule.
constexpr double kRightOfWayToleranceM = 1.0;
// Another vehicle whose closest approach on the present courses is within this many separation
// radii (and lies ahead) is in conflict: keep right of it.
constexpr double kConflictRadii = 2.0;

}  // namespace

const char* to_string(ClearanceMode mode) {
  switch (mode) {
    case ClearanceMode::swept: return "swept";
    case ClearanceMode::per_point: return "per_point";
  }
  return "?";
}

const params::Table<IdwaConfig>& idwa_params() {
  using params::Range;
  using C = IdwaConfig;
  static const params::Table<IdwaConfig> table = [] {
    params::Table<C> t("idwa");
    t.add("heading_weight", "", &C::heading_weight, Range::at_least(0), "paper 6.3 (alpha_1)", "eq. 16 heading weight (the three not all 0)");
    t.add("clearance_weight", "", &C::clearance_weight, Range::at_least(0), "paper 6.3 (alpha_2)", "eq. 16 dist weight");
    t.add("speed_weight", "", &C::speed_weight, Range::at_least(0), "paper 6.3 (alpha_3)", "eq. 16 vel weight");
    t.add("predict_dt_s", "s", &C::predict_dt_s, Range::left_open(0, 10), "paper 4.1", "rollout step");
    t.add("predict_steps", "", &C::predict_steps, Range::closed(1, 1000), "paper 4.1", "rollout steps");
    t.add("control_period_s", "s", &C::control_period_s, Range::left_open(0, 10), "ours (the paper's 0.1 s step)",
          "executive period and eq. 13's Delta t");
    t.add("speed_resolution_mps", "m/s", &C::speed_resolution_mps, Range::above(0), "paper 6.3", "speed sampling step");
    t.add("omega_resolution_degps", "deg/s", &C::omega_resolution_radps, Range::above(0), "ours (paper: none)",
          "turn-rate sampling step", deg_to_rad, rad_to_deg);
    t.add("safety_radius_m", "m", &C::safety_radius_m, Range::at_least(0), "ours (paper: none)", "hard rejection radius");
    t.add("clearance_cap_m", "m", &C::clearance_cap_m, Range::above(0), "ours", "dist term saturates here (> safety_radius_m)");
    t.add("sweep_steps", "", &C::sweep_steps, Range::closed(1, 1000), "ours", "prediction steps per swept query (<= predict_steps)");
    t.add("braking_limit", "", &C::braking_limit, Range{}, "paper eq. 14-15", "reject candidates that cannot brake within their clearance (off: plain DWA)");
    t.add("heading_to_goal", "", &C::heading_to_goal, Range{}, "paper section 4 (classic DWA)",
          "eq. 16 heading aims at the final goal, not the next key node (on: classic DWA)");
    t.rule([](const C& c) -> Result<void> {
      if (c.heading_weight + c.clearance_weight + c.speed_weight <= 0) return Error{"heading_weight", "the three weights must not all be 0"};
      if (c.clearance_cap_m <= c.safety_radius_m) return Error{"clearance_cap_m", "must be above safety_radius_m"};
      if (c.sweep_steps > c.predict_steps) return Error{"sweep_steps", "must not exceed predict_steps"};
      return {};
    });
    return t;
  }();
  return table;
}

Result<void> IdwaConfig::validate() const { return idwa_params().validate(*this); }

IdwaCounters& IdwaCounters::operator+=(const IdwaCounters& o) {
  cycles += o.cycles;
  fallbacks += o.fallbacks;
  candidates += o.candidates;
  rejected_safety += o.rejected_safety;
  rejected_braking += o.rejected_braking;
  queries += o.queries;
  escapes += o.escapes;
  rejected_separation += o.rejected_separation;
  separation_holds += o.separation_holds;
  return *this;
}

Idwa::Idwa(const IdwaConfig& config, const VehicleLimits& limits) : config_(config), limits_(limits) {
  assert(config.validate().ok() && limits.validate().ok());
  const double tc = config_.control_period_s;
  // The widest window: a full period of braking plus one of acceleration, +-alpha*tc in omega.
  const int nv = static_cast<int>(std::floor((limits_.accel_mps2 + limits_.decel_mps2) * tc / config_.speed_resolution_mps)) + 2;
  const int nw = static_cast<int>(std::floor(2.0 * limits_.alpha_max_radps2 * tc / config_.omega_resolution_radps)) + 2;
  candidates_.resize(static_cast<std::size_t>(nv) * static_cast<std::size_t>(nw));
  rollout_.resize(static_cast<std::size_t>(config_.predict_steps) + 1);
  best_rollout_.resize(static_cast<std::size_t>(config_.predict_steps));
}

int Idwa::set_moving_disks(std::span<const MovingDisk> disks) {
  const std::size_t n = std::min(disks.size(), movers_.size());
  std::copy(disks.begin(), disks.begin() + static_cast<std::ptrdiff_t>(n), movers_.begin());
  mover_count_ = static_cast<int>(n);
  return mover_count_;
}

void Idwa::select_movers(const VehicleState& s, double reach_m) {
  IdwaDecision& d = decision_;
  active_count_ = 0;
  const double horizon = config_.predict_dt_s * config_.predict_steps;
  const double cap = config_.clearance_cap_m;
  const Vec2 fwd{std::cos(s.heading_rad), std::sin(s.heading_rad)};
  const Vec2 own_vel = fwd * s.v_mps;
  for (int i = 0; i < mover_count_; ++i) {
    const MovingDisk& m = movers_[i];
    const Vec2 rel = m.position_m - s.position_m;
    const double d0 = rel.norm();
    d.nearest_vehicle_m = std::min(d.nearest_vehicle_m, d0);
    // Beyond the cap from every point either can reach over the horizon: it cannot matter.
    if (d0 - reach_m - m.velocity_mps.norm() * horizon - m.radius_m > cap) continue;
    ActiveDisk& a = active_[active_count_++];
    a.disk = m;
    a.d0_m = d0;
    // Already inside the separation (it launched or turned close): do not get any closer.
    a.threshold_m = std::min(m.radius_m, d0 - kRecoverToleranceM);
    // Closest approach on the present courses, within the horizon.
    const Vec2 w = m.velocity_mps - own_vel;
    const double w2 = w.dot(w);
    const double t = w2 > 1e-12 ? std::clamp(-rel.dot(w) / w2, 0.0, horizon) : 0.0;
    a.conflict = rel.dot(fwd) > 0.0 && (rel + w * t).norm() < kConflictRadii * m.radius_m;
  }
}

double Idwa::separation_clearance(bool& breach) const {
  const int n = config_.predict_steps;
  const double dt = config_.predict_dt_s;
  double clearance = config_.clearance_cap_m;
  breach = false;
  for (int i = 0; i < active_count_; ++i) {
    const ActiveDisk& a = active_[i];
    double min2 = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= n; ++k) {
      const Vec2 q = a.disk.position_m + a.disk.velocity_mps * (dt * k);
      const Vec2 e = rollout_[k] - q;
      min2 = std::min(min2, e.dot(e));
    }
    const double dmin = std::sqrt(min2);
    if (dmin < a.threshold_m) {
      breach = true;
      return 0.0;
    }
    clearance = std::min(clearance, dmin - a.disk.radius_m);
  }
  return std::max(clearance, 0.0);
}

bool Idwa::wrong_side(Vec2 from_m) const {
  const Vec2 end = rollout_[config_.predict_steps] - from_m;
  for (int i = 0; i < active_count_; ++i) {
    const ActiveDisk& a = active_[i];
    if (!a.conflict) continue;
    const Vec2 los = a.disk.position_m - from_m;
    const double len = los.norm();
    if (len > 0 && los.cross(end) / len > kRightOfWayToleranceM) return true;
  }
  return false;
}

void Idwa::roll_out(const VehicleState& s, double v, double omega) {
  const int n = config_.predict_steps;
  const double dt = config_.predict_dt_s;
  // The exact arc (integrate_arc's closed form), with sin/cos advanced by rotation.
  const double dth = omega * dt;
  const double c0 = std::cos(s.heading_rad);
  const double s0 = std::sin(s.heading_rad);
  rollout_[0] = s.position_m;
  if (std::abs(dth) < 1e-9) {
    const Vec2 step{c0 * v * dt, s0 * v * dt};
    for (int k = 1; k <= n; ++k) rollout_[k] = s.position_m + step * static_cast<double>(k);
    return;
  }
  const double r = v / omega;
  const double cd = std::cos(dth);
  const double sd = std::sin(dth);
  double ck = c0;
  double sk = s0;
  for (int k = 1; k <= n; ++k) {
    const double cn = ck * cd - sk * sd;
    sk = sk * cd + ck * sd;
    ck = cn;
    rollout_[k] = s.position_m + Vec2{sk - s0, c0 - ck} * r;
  }
}

double Idwa::rollout_clearance(double v, double omega, double d0, ThreatField& field, int& queries, bool& breach) {
  const int n = config_.predict_steps;
  const double cap = config_.clearance_cap_m;
  // Below the safety radius already (a pop-up appeared close): do not get any closer.
  const double threshold = std::min(config_.safety_radius_m, d0 - kRecoverToleranceM);
  double clearance = cap;
  breach = false;
  if (config_.clearance_mode == ClearanceMode::per_point) {
    for (int k = 1; k <= n; ++k) {
      const Proximity p = field.nearest(rollout_[k], cap);
      ++queries;
      clearance = std::min(clearance, p.distance_m);
      if (clearance < threshold) {
        breach = true;
        break;
      }
    }
  } else {
    swept_clearance(v, omega, d0, field, queries, threshold, clearance, breach);
  }
  if (!breach && d0 < config_.safety_radius_m && v > 0.0) {
    // Recovering: the rollout must take the vehicle out, not along the edge (which, one
    // tolerance per cycle, would creep inwards). A turn in place (v = 0, a vehicle at rest that
    // may hover) moves nothing, so it cannot creep: it stays admissible, and that is how a
    // vehicle that stopped facing the edge of the band turns away from it (it deadlocked
    // before, docs/executive.md#safety-radius-and-braking).
    const Proximity end = field.nearest(rollout_[n], config_.safety_radius_m);
    ++queries;
    if (end.contact || end.distance_m <= d0) breach = true;
  }
  return std::max(clearance, 0.0);
}

void Idwa::swept_clearance(double v, double omega, double d0, ThreatField& field, int& queries, double threshold,
                           double& clearance, bool& breach) {
  const int n = config_.predict_steps;
  const double dt = config_.predict_dt_s;
  const int m = config_.sweep_steps;
  const double dth = std::abs(omega * dt);
  const bool straight = dth < 1e-9;
  const double radius = straight ? 0.0 : std::abs(v / omega);
  for (int a = 1; a <= n; a += m) {
    const int b = std::min(a + m, n);
    // Every point of the chunk lies within its arc length from the vehicle, so the clearance
    // at the vehicle bounds it from below: no query when that cannot lower the minimum.
    const double reach = v * dt * b;
    if (d0 - reach >= clearance) continue;
    // Chord of the chunk, less the sagitta: a lower bound on the arc's clearance.
    const double sag = straight ? 0.0 : radius * (1.0 - std::cos(0.5 * dth * (b - a)));
    // Once a chunk was in contact the minimum is -sag of that chunk, and a shorter chunk's
    // clearance + sag can fall to zero or below: then no answer (lb >= -sag >= clearance) can
    // lower the minimum, and the field takes no negative range.
    if (clearance + sag <= 0.0) continue;
    const Proximity p = field.nearest_along(rollout_[a], rollout_[b], clearance + sag);
    ++queries;
    const double lb = p.contact ? -sag : p.distance_m - sag;
    clearance = std::min(clearance, lb);
    if (clearance < threshold) {
      breach = true;
      return;
    }
    if (b == n) break;
  }
}

const IdwaDecision& Idwa::step(const VehicleState& s, Vec2 local_goal_m, ThreatField& field, double v_cap_mps) {
  IdwaDecision& d = decision_;
  d = IdwaDecision{};
  const Window w = window(s);
  double v_hi = w.v_hi;
  if (v_cap_mps < v_hi) v_hi = std::max(w.v_lo, v_cap_mps);
  const int nv = std::min(sample_count(w.v_lo, v_hi, config_.speed_resolution_mps),
                          static_cast<int>(candidates_.size()));
  const int nw = sample_count(w.omega_lo, w.omega_hi, config_.omega_resolution_radps);
  assert(nv * nw <= static_cast<int>(candidates_.size()));

  const double horizon = config_.predict_dt_s * config_.predict_steps;
  const double reach = v_hi * horizon;
  int queries = 0;
  d.nearest = field.nearest(s.position_m, config_.clearance_cap_m + reach);
  ++queries;
  const double d0 = d.nearest.contact ? 0.0 : d.nearest.distance_m;
  count_ = 0;
  active_count_ = 0;
  if (mover_count_ > 0) select_movers(s, reach);
  if (d.nearest.contact && d.nearest.kind == ThreatKind::popup) {
    // With contact the field gives the pop-up's centre as the point.
    escape(s, w, d.nearest.point_m, field, queries);
    return finish_cycle(s, queries);
  }

  double sum_heading = 0.0;
  double sum_clearance = 0.0;
  double sum_speed = 0.0;
  // The candidates rejected only by the keep-right rule, summed apart: when nothing else is
  // admissible the rule is waived and they are scored (a rule of the road never forces a stop).
  double row_heading = 0.0;
  double row_clearance = 0.0;
  double row_speed = 0.0;
  for (int iv = 0; iv < nv; ++iv) {
    const double v = sample_at(w.v_lo, v_hi, config_.speed_resolution_mps, iv, nv);
    for (int iw = 0; iw < nw; ++iw) {
      const double om = sample_at(w.omega_lo, w.omega_hi, config_.omega_resolution_radps, iw, nw);
      Candidate& c = candidates_[count_];
      c = Candidate{};
      c.v_mps = v;
      c.omega_radps = om;
      bool breach = false;
      roll_out(s, v, om);
      c.clearance_m = rollout_clearance(v, om, d0, field, queries, breach);
      bool sep_breach = false;
      bool wrong = false;
      if (active_count_ > 0 && !breach) {
        c.clearance_m = std::min(c.clearance_m, separation_clearance(sep_breach));
        if (!sep_breach) wrong = wrong_side(s.position_m);
      }
      const Vec2 end = rollout_[config_.predict_steps];
      const double end_heading = s.heading_rad + om * horizon;
      const Vec2 to_goal = local_goal_m - end;
      const double bearing = std::atan2(to_goal.y, to_goal.x);
      c.heading = kPi - std::abs(wrap_angle(bearing - end_heading));
      if (breach) {
        c.rejection = Rejection::safety_radius;
        ++d.stats.rejected_safety;
      } else if (sep_breach) {
        c.rejection = Rejection::separation;
        ++d.stats.rejected_separation;
      } else if (config_.braking_limit && iv > 0 && v > std::sqrt(2.0 * limits_.decel_mps2 * c.clearance_m)) {
        // Eq. 14 (speed part), D = the rollout's predicted clearance (docs/model.md). The window's
        // lowest speed is kept: it already brakes hardest.
        c.rejection = Rejection::braking;
        ++d.stats.rejected_braking;
      } else if (wrong) {
        c.rejection = Rejection::right_of_way;
        ++d.stats.rejected_right_of_way;
        row_heading += c.heading;
        row_clearance += c.clearance_m;
        row_speed += v;
      } else {
        sum_heading += c.heading;
        sum_clearance += c.clearance_m;
        sum_speed += v;
        ++d.stats.admissible;
      }
      ++count_;
    }
  }
  d.stats.candidates = count_;
  if (d.stats.admissible == 0 && d.stats.rejected_right_of_way > 0) {
    d.right_of_way_waived = true;
    for (int i = 0; i < count_; ++i) {
      if (candidates_[i].rejection == Rejection::right_of_way) candidates_[i].rejection = Rejection::none;
    }
    d.stats.admissible = d.stats.rejected_right_of_way;
    sum_heading = row_heading;
    sum_clearance = row_clearance;
    sum_speed = row_speed;
  }

  // Eq. 17: each term over its sum across the admissible candidates, then eq. 16.
  double best_score = -1.0;
  for (int i = 0; i < count_; ++i) {
    Candidate& c = candidates_[i];
    if (c.rejection != Rejection::none) continue;
    const double h = sum_heading > 0 ? c.heading / sum_heading : 0.0;
    const double cl = sum_clearance > 0 ? c.clearance_m / sum_clearance : 0.0;
    const double sp = sum_speed > 0 ? c.v_mps / sum_speed : 0.0;
    c.score = config_.heading_weight * h + config_.clearance_weight * cl + config_.speed_weight * sp;
    if (c.score > best_score) {
      best_score = c.score;
      d.best = i;
    }
  }

  return finish_cycle(s, queries);
}

const IdwaDecision& Idwa::finish_cycle(const VehicleState& s, int queries) {
  IdwaDecision& d = decision_;
  const Window w = window(s);
  const double d0 = d.nearest.contact ? 0.0 : d.nearest.distance_m;
  d.stats.candidates = count_;
  double v_cmd = 0.0;
  double w_cmd = 0.0;
  if (d.best >= 0) {
    v_cmd = candidates_[d.best].v_mps;
    w_cmd = candidates_[d.best].omega_radps;
    d.predicted_clearance_m = candidates_[d.best].clearance_m;
  } else {
    // Fallback: brake as hard as the window allows and turn as tightly as it allows away from
    // the nearest thing (to the right when it lies to the left of the heading, and back).
    d.fallback = true;
    d.stats.fallback = true;
    v_cmd = w.v_lo;
    // Fleets: the other vehicle whose disk edge is nearest, when it is nearer than any threat.
    int vehicle = -1;
    double vehicle_edge = d.nearest.kind == ThreatKind::none ? std::numeric_limits<double>::infinity() : d0;
    for (int i = 0; i < active_count_; ++i) {
      const double edge = active_[i].d0_m - active_[i].disk.radius_m;
      if (edge < vehicle_edge) {
        vehicle_edge = edge;
        vehicle = i;
      }
    }
    d.separation_hold = d.stats.rejected_separation > 0;
    if (vehicle >= 0) {
      const Vec2 fwd{std::cos(s.heading_rad), std::sin(s.heading_rad)};
      const bool other_left = fwd.cross(active_[vehicle].disk.position_m - s.position_m) > 0.0;
      w_cmd = other_left ? w.omega_lo : w.omega_hi;
    } else if (d.nearest.kind == ThreatKind::none) {
      w_cmd = std::clamp(s.omega_radps, w.omega_lo, w.omega_hi);
    } else {
      const Vec2 fwd{std::cos(s.heading_rad), std::sin(s.heading_rad)};
      const bool threat_left = fwd.cross(d.nearest.point_m - s.position_m) > 0.0;
      w_cmd = threat_left ? w.omega_lo : w.omega_hi;
    }
  }
  d.command = {v_cmd, w_cmd};
  // The chosen rollout, for status and pictures.
  roll_out(s, v_cmd, w_cmd);
  std::copy(rollout_.begin() + 1, rollout_.end(), best_rollout_.begin());
  if (d.fallback) d.predicted_clearance_m = d0;

  d.stats.queries = queries;
  ++counters_.cycles;
  counters_.candidates += static_cast<std::uint64_t>(count_);
  counters_.rejected_safety += static_cast<std::uint64_t>(d.stats.rejected_safety);
  counters_.rejected_braking += static_cast<std::uint64_t>(d.stats.rejected_braking);
  counters_.queries += static_cast<std::uint64_t>(queries);
  if (d.fallback) ++counters_.fallbacks;
  if (d.escaping) ++counters_.escapes;
  counters_.rejected_separation += static_cast<std::uint64_t>(d.stats.rejected_separation);
  if (d.separation_hold) ++counters_.separation_holds;
  return d;
}

void Idwa::escape(const VehicleState& s, const Window& w, Vec2 centre_m, ThreatField& field, int& queries) {
  IdwaDecision& d = decision_;
  d.escaping = true;
  const int n = config_.predict_steps;
  const int m = config_.sweep_steps;
  const double cap = config_.clearance_cap_m;
  const double now_out = distance(s.position_m, centre_m);
  const Proximity terrain0 = field.nearest(s.position_m, cap, kMaskTerrain);
  ++queries;
  const double t0 = terrain0.contact ? 0.0 : terrain0.distance_m;
  const double threshold = std::min(config_.safety_radius_m, t0 - kRecoverToleranceM);
  const int nv = std::min(sample_count(w.v_lo, w.v_hi, config_.speed_resolution_mps), static_cast<int>(candidates_.size()));
  const int nw = sample_count(w.omega_lo, w.omega_hi, config_.omega_resolution_radps);
  double best_out = 0.0;
  for (int iv = 0; iv < nv; ++iv) {
    const double v = sample_at(w.v_lo, w.v_hi, config_.speed_resolution_mps, iv, nv);
    for (int iw = 0; iw < nw; ++iw) {
      const double om = sample_at(w.omega_lo, w.omega_hi, config_.omega_resolution_radps, iw, nw);
      Candidate& c = candidates_[count_++];
      c = Candidate{};
      c.v_mps = v;
      c.omega_radps = om;
      roll_out(s, v, om);
      // Terrain along the rollout, chunk by chunk (chords: the sagitta is small at these lengths).
      double clearance = cap;
      for (int a = 0; a < n && clearance >= threshold; a += m) {
        const int b = std::min(a + m, n);
        const Proximity p = field.nearest_along(rollout_[a], rollout_[b], clearance, kMaskTerrain);
        ++queries;
        clearance = std::min(clearance, p.contact ? 0.0 : p.distance_m);
      }
      c.clearance_m = std::max(clearance, 0.0);
      bool sep_breach = false;
      if (active_count_ > 0 && clearance >= threshold) c.clearance_m = std::min(c.clearance_m, separation_clearance(sep_breach));
      const double out = distance(rollout_[n], centre_m) - now_out;
      c.heading = out;
      if (clearance < threshold || !(out > 0.0)) {
        c.rejection = Rejection::safety_radius;
        ++d.stats.rejected_safety;
      } else if (sep_breach) {
        c.rejection = Rejection::separation;
        ++d.stats.rejected_separation;
      } else if (config_.braking_limit && iv > 0 && v > std::sqrt(2.0 * limits_.decel_mps2 * c.clearance_m)) {
        c.rejection = Rejection::braking;
        ++d.stats.rejected_braking;
      } else {
        ++d.stats.admissible;
        c.score = out;
        if (out > best_out) {
          best_out = out;
          d.best = count_ - 1;
        }
      }
    }
  }
}

}  // namespace hexnav::executive
