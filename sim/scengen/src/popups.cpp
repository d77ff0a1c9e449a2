#include "hexnav/scengen/popups.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "hexnav/common/rng.hpp"
#include "rounding.hpp"

namespace hexnav::scengen {
namespace {

// The generator's rounding, so a scenario with placed pop-ups reads as well in YAML (whole
// metres at 1000 m spacing) and round-trips exactly.
using detail::length_decimals;
using detail::round_to_decimals;

// Enough for 16 pop-ups on any path that has room for them; bounded so a path that has no room
// fails in milliseconds instead of looping.
constexpr int kRounds = 8;
constexpr int kAttemptsPerPopup = 256;

Error bad(const char* field, const std::string& what) { return Error{field, what}; }

bool finite_range(double lo, double hi) { return std::isfinite(lo) && std::isfinite(hi) && lo <= hi; }

std::string km(double metres) { return fmt::format("{:.1f} km", metres / 1000.0); }

// The path as a polyline through cell centres with cumulative arc lengths.
struct Polyline {
  std::vector<Vec2> points;
  std::vector<double> arc;  // arc[k]: length from points[0] to points[k]

  double length() const { return arc.back(); }

  // The point at arc length s and the unit direction of the (non-degenerate) segment holding it.
  std::pair<Vec2, Vec2> at(double s) const {
    const auto it = std::upper_bound(arc.begin(), arc.end(), s);
    std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - arc.begin() - 1, 0));
    k = std::min(k, points.size() - 2);
    // A cell repeated in the path is a zero-length segment: it has no direction.
    while (k > 0 && arc[k + 1] == arc[k]) --k;
    while (k + 2 < points.size() && arc[k + 1] == arc[k]) ++k;
    const double len = arc[k + 1] - arc[k];
    const Vec2 dir = (points[k + 1] - points[k]) * (1.0 / len);
    const double t = std::clamp((s - arc[k]) / len, 0.0, 1.0);
    return {points[k] + (points[k + 1] - points[k]) * t, dir};
  }

  // The first arc length at which the polyline is within r of c (closed disk), if any.
  std::optional<double> first_entry(Vec2 c, double r) const {
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      const Vec2 f = points[k] - c;
      if (f.dot(f) <= r * r) return arc[k];
      const Vec2 ab = points[k + 1] - points[k];
      const double a2 = ab.dot(ab);
      if (a2 == 0.0) continue;
      // |f + t ab| = r; points[k] is outside, so the smaller root is where the segment enters.
      const double b = f.dot(ab);
      const double disc = b * b - a2 * (f.dot(f) - r * r);
      if (disc < 0.0) continue;
      const double t = (-b - std::sqrt(disc)) / a2;
      if (t >= 0.0 && t <= 1.0) return arc[k] + t * (arc[k + 1] - arc[k]);
    }
    return std::nullopt;
  }
};

struct Placed {
  Popup popup;
  double entry_m = 0.0;  // arc length where the path first touches the disk
};

}  // namespace

Result<bool> validate(const PopupPlacement& p) {
  if (p.count < 0 || p.count > 16) return bad("count", "must be in 0..16");
  if (!finite_range(p.radius_min_frac, p.radius_max_frac) || p.radius_min_frac <= 0.0) {
    return bad("radius_min_frac", "radii must satisfy 0 < radius_min_frac <= radius_max_frac");
  }
  if (!finite_range(p.along_min_frac, p.along_max_frac) || p.along_min_frac < 0.0 || p.along_max_frac > 1.0) {
    return bad("along_min_frac", "must satisfy 0 <= along_min_frac <= along_max_frac <= 1");
  }
  if (!(std::isfinite(p.lateral_max_frac) && p.lateral_max_frac >= 0.0)) {
    return bad("lateral_max_frac", "must be a finite number >= 0");
  }
  if (!(std::isfinite(p.cruise_speed_mps) && p.cruise_speed_mps > 0.0)) {
    return bad("cruise_speed_mps", "must be a finite number > 0");
  }
  if (!finite_range(p.lead_min_s, p.lead_max_s) || p.lead_min_s < 0.0) {
    return bad("lead_min_s", "must satisfy 0 <= lead_min_s <= lead_max_s");
  }
  if (!(std::isfinite(p.min_separation_frac) && p.min_separation_frac >= 0.0)) {
    return bad("min_separation_frac", "must be a finite number >= 0");
  }
  if (!(std::isfinite(p.endpoint_clearance_frac) && p.endpoint_clearance_frac >= 0.0)) {
    return bad("endpoint_clearance_frac", "must be a finite number >= 0");
  }
  return true;
}

Result<std::vector<Popup>> place_popups(const Scenario& s, std::span<const Cell> path, const PopupPlacement& p,
                                        std::uint64_t seed) {
  if (auto ok = validate(p); !ok) return ok.error();
  if (p.count == 0) return std::vector<Popup>{};
  const Grid& grid = s.map.grid();
  if (path.size() < 2) {
    return bad("path", "has " + std::to_string(path.size()) + " cell(s); pop-ups need a path of at least 2");
  }
  Polyline line;
  line.points.reserve(path.size());
  line.arc.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!grid.contains(path[i])) return bad("path", "cell " + to_string(path[i]) + " at index " + std::to_string(i) + " is off the grid");
    line.points.push_back(grid.center(path[i]));
    line.arc.push_back(i == 0 ? 0.0 : line.arc.back() + distance(line.points[i - 1], line.points[i]));
  }
  const double total = line.length();
  if (!(total > 0.0)) return bad("path", "has zero length (one cell repeated)");

  const double spacing = grid.spacing_m();
  const int decimals = length_decimals(spacing);
  const Vec2 start_c = grid.center(s.start);
  const Vec2 goal_c = grid.center(s.goal);
  const double keep_apart = p.min_separation_frac * spacing;
  const double clearance = p.endpoint_clearance_frac * spacing;

  long long near_endpoint = 0;
  long long too_close = 0;
  long long off_path = 0;
  std::size_t best = 0;
  std::vector<Placed> placed;
  Rng rng(seed);
  // Greedy placement can box itself in (early pop-ups taking the room later ones need), so a
  // failed round starts over with fresh draws rather than failing at once.
  for (int round = 0; round < kRounds; ++round) {
    placed.clear();
    for (int i = 0; i < p.count; ++i) {
      bool done = false;
      for (int attempt = 0; attempt < kAttemptsPerPopup && !done; ++attempt) {
        // Always four draws per attempt, so the stream does not depend on which rule rejects.
        const double u = rng.uniform(p.along_min_frac, p.along_max_frac);
        const double lateral = rng.uniform(-p.lateral_max_frac, p.lateral_max_frac) * spacing;
        const double radius_raw = rng.uniform(p.radius_min_frac, p.radius_max_frac) * spacing;
        const double lead = rng.uniform(p.lead_min_s, p.lead_max_s);

        const auto [anchor, dir] = line.at(u * total);
        const Vec2 raw = anchor + Vec2{-dir.y, dir.x} * lateral;
        const Vec2 c{round_to_decimals(raw.x, decimals), round_to_decimals(raw.y, decimals)};
        const double rounded = round_to_decimals(radius_raw, decimals);
        const double r = rounded > 0.0 ? rounded : radius_raw;

        const double ds = distance(c, start_c);
        const double dg = distance(c, goal_c);
        if (ds < r + clearance || dg < r + clearance || ds <= r || dg <= r) {
          ++near_endpoint;
          continue;
        }
        if (std::any_of(placed.begin(), placed.end(),
                        [&](const Placed& q) { return distance(q.popup.center_m, c) < keep_apart; })) {
          ++too_close;
          continue;
        }
        // Only when the lateral offset exceeds the radius can the disk miss the path.
        const std::optional<double> entry = line.first_entry(c, r);
        if (!entry) {
          ++off_path;
          continue;
        }
        // Rounded down, so the vehicle is never closer than lead * cruise when it appears; the
        // epsilon keeps 12.3 from flooring to 12.2 through a representation error.
        const double appear = std::floor((*entry / p.cruise_speed_mps - lead) * 10.0 + 1e-9) / 10.0;
        Placed q;
        q.popup.center_m = c;
        q.popup.radius_m = r;
        q.popup.appear_s = std::max(0.0, appear);
        q.entry_m = *entry;
        placed.push_back(std::move(q));
        done = true;
      }
      if (!done) break;
    }
    best = std::max(best, placed.size());
    if (static_cast<int>(placed.size()) == p.count) break;
  }
  if (static_cast<int>(placed.size()) != p.count) {
    std::string why = "could not place pop-up " + std::to_string(best + 1) + " of " + std::to_string(p.count) + " on a " +
                      km(total) + " path (" + km((p.along_max_frac - p.along_min_frac) * total) +
                      " between along_min_frac and along_max_frac) after " + std::to_string(kRounds) + " rounds of " +
                      std::to_string(kAttemptsPerPopup) + " draws per pop-up; draws rejected: " +
                      std::to_string(near_endpoint) + " too near the start or goal (endpoint_clearance_frac), " +
                      std::to_string(too_close) + " too near another pop-up (min_separation_frac), " +
                      std::to_string(off_path) + " missing the path (lateral_max_frac > radius)";
    return bad("path", why + "; use a longer path or fewer pop-ups");
  }

  // Names follow appearance so "popup-1" is the first the vehicle meets in the log.
  std::stable_sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) {
    if (a.popup.appear_s != b.popup.appear_s) return a.popup.appear_s < b.popup.appear_s;
    return a.entry_m < b.entry_m;
  });
  std::vector<Popup> out;
  out.reserve(placed.size());
  for (std::size_t i = 0; i < placed.size(); ++i) {
    Popup pop = std::move(placed[i].popup);
    pop.name = "popup-" + std::to_string(i + 1);
    out.push_back(std::move(pop));
  }
  return out;
}

}  // namespace hexnav::scengen
