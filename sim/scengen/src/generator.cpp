#include "hexnav/scengen/generator.hpp"

#include "hexnav/common/rng.hpp"
#include "rounding.hpp"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace hexnav::scengen {
namespace {

using detail::length_decimals;
using detail::round_to_decimals;

// Draws come from hexnav::Rng, never std:: distributions (they differ between standard
// libraries): the committed random-*.yaml files must come out byte for byte everywhere.

// A radius rounded like round_to_decimals, kept unrounded if rounding would make it 0.
double positive_length(double x, int decimals) {
  const double rounded = round_to_decimals(x, decimals);
  return rounded > 0.0 ? rounded : x;
}

bool valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-';
  });
}

Error bad(const char* field, const std::string& what) { return Error{field, what}; }

bool finite_range(double lo, double hi) { return std::isfinite(lo) && std::isfinite(hi) && lo <= hi; }

// Cells of `grid` whose centres lie in the disk, visiting only the rows and columns it spans.
void for_cells_in_disk(const Grid& grid, Vec2 center, double radius, const std::function<void(Cell)>& visit) {
  const double pitch = grid.layout() == Layout::hex ? grid.spacing_m() * std::sqrt(3.0) / 2.0 : grid.spacing_m();
  const int row_lo = std::max(0, static_cast<int>(std::floor((center.y - radius) / pitch)));
  const int row_hi = std::min(grid.rows() - 1, static_cast<int>(std::ceil((center.y + radius) / pitch)));
  const int col_lo = std::max(0, static_cast<int>(std::floor((center.x - radius) / grid.spacing_m())) - 1);
  const int col_hi = std::min(grid.cols() - 1, static_cast<int>(std::ceil((center.x + radius) / grid.spacing_m())) + 1);
  for (int r = row_lo; r <= row_hi; ++r) {
    for (int c = col_lo; c <= col_hi; ++c) {
      const Vec2 d = grid.center({r, c}) - center;
      if (d.dot(d) <= radius * radius) visit({r, c});
    }
  }
}

// A point in the unit disk by rejection (no trigonometry: libm results may differ by an ulp
// between platforms, and the draws must not).
Vec2 unit_disk_point(Rng& rng) {
  for (;;) {
    const Vec2 p{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
    if (p.dot(p) <= 1.0) return p;
  }
}

// Frees the cheapest corridor from start to goal, where entering an obstacle costs far more
// than entering a free cell, so it cuts through a blob's thinnest part. square8 carves with
// orthogonal moves only: a diagonal would also need its two side cells free.
void carve_corridor(Map& map, Cell start, Cell goal) {
  const Grid& grid = map.grid();
  constexpr long long kObstaclePenalty = 1000;
  const int n = grid.cell_count();
  std::vector<long long> dist(static_cast<std::size_t>(n), std::numeric_limits<long long>::max());
  std::vector<int> prev(static_cast<std::size_t>(n), -1);
  using Item = std::pair<long long, int>;  // (cost, cell index): ties break on the index
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int s = grid.index(start);
  const int g = grid.index(goal);
  dist[static_cast<std::size_t>(s)] = 0;
  open.push({0, s});
  const int step = grid.layout() == Layout::square8 ? 2 : 1;
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d != dist[static_cast<std::size_t>(i)]) continue;
    if (i == g) break;
    for (int dir = 0; dir < grid.direction_count(); dir += step) {
      const auto nb = grid.neighbor(grid.cell(i), dir);
      if (!nb) continue;
      const int j = grid.index(*nb);
      const long long nd = d + 1 + (map.is_free(j) ? 0 : kObstaclePenalty);
      if (nd < dist[static_cast<std::size_t>(j)]) {
        dist[static_cast<std::size_t>(j)] = nd;
        prev[static_cast<std::size_t>(j)] = i;
        open.push({nd, j});
      }
    }
  }
  for (int i = g; i != -1; i = prev[static_cast<std::size_t>(i)]) map.set_obstacle(grid.cell(i), false);
}

UncertainDistribution draw_distribution(Rng& rng, DistKind kind, const GeneratorParams& p) {
  // Work in hundredths so every written parameter is a short decimal.
  const long long e = std::llround(rng.uniform(p.threat_cost_min, p.threat_cost_max) * 100.0);
  const long long spread = std::llround(static_cast<double>(e) * rng.uniform(0.2, 0.5));
  const auto h = [](long long v) { return static_cast<double>(v) / 100.0; };
  std::vector<double> params;
  switch (kind) {
    case DistKind::linear: params = {h(e - spread), h(e + spread)}; break;
    case DistKind::zigzag: params = {h(e - spread), h(e), h(e + spread)}; break;
    case DistKind::normal: params = {h(e), h(std::max<long long>(spread, 1))}; break;
    case DistKind::lognormal: {
      if (e <= 0) {
        params = {0.0};
        kind = DistKind::constant;
        break;
      }
      // E = sqrt(3) sigma exp(mu) / sin(sqrt(3) sigma), solved for mu.
      const double sigma = round_to_decimals(rng.uniform(0.2, 0.6), 2);
      const double k = std::sqrt(3.0) * sigma;
      params = {round_to_decimals(std::log(h(e) * std::sin(k) / k), 3), sigma};
      break;
    }
    case DistKind::constant: params = {h(e)}; break;
  }
  auto dist = UncertainDistribution::make(kind, params);
  assert(dist.ok());
  return *dist;
}

// A disk centre near a random cell centre, away from start and goal when possible.
Vec2 draw_center(Rng& rng, const Grid& grid, Cell start, Cell goal, double radius, int decimals) {
  const double keep_out = radius + 0.5 * grid.spacing_m();
  Vec2 c;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Cell cell{rng.below(grid.rows()), rng.below(grid.cols())};
    const Vec2 jitter{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
    const Vec2 raw = grid.center(cell) + jitter * grid.spacing_m();
    c = {round_to_decimals(raw.x, decimals), round_to_decimals(raw.y, decimals)};
    if (distance(c, grid.center(start)) > keep_out && distance(c, grid.center(goal)) > keep_out) break;
  }
  return c;
}

}  // namespace

Result<bool> validate(const GeneratorParams& p) {
  if (!p.name.empty() && !valid_name(p.name)) return bad("name", "must be letters, digits, '_', '.' and '-' only");
  if (p.rows < 2 || p.rows > 4096) return bad("rows", "must be in 2..4096");
  if (p.cols < 2 || p.cols > 4096) return bad("cols", "must be in 2..4096");
  if (!std::isfinite(p.spacing_m) || p.spacing_m <= 0.0) return bad("spacing_m", "must be a finite number > 0");
  if (!(p.obstacle_density >= 0.0 && p.obstacle_density <= 0.6)) return bad("obstacle_density", "must be in [0, 0.6]");
  if (!finite_range(p.blob_radius_min_cells, p.blob_radius_max_cells) || p.blob_radius_min_cells <= 0.0) {
    return bad("blob_radius_min_cells", "blob radii must satisfy 0 < min <= max");
  }
  if (!(p.corner_fraction > 0.0 && p.corner_fraction <= 0.5)) return bad("corner_fraction", "must be in (0, 0.5]");
  if (!(std::isfinite(p.clear_radius_cells) && p.clear_radius_cells >= 0.0)) {
    return bad("clear_radius_cells", "must be a finite number >= 0");
  }
  if (p.threat_count < 0 || p.threat_count > 10000) return bad("threat_count", "must be in 0..10000");
  if (!finite_range(p.threat_radius_min_cells, p.threat_radius_max_cells) || p.threat_radius_min_cells <= 0.0) {
    return bad("threat_radius_min_cells", "threat radii must satisfy 0 < min <= max");
  }
  if (!finite_range(p.threat_cost_min, p.threat_cost_max) || p.threat_cost_min < 0.0) {
    return bad("threat_cost_min", "threat costs must satisfy 0 <= min <= max");
  }
  if (p.popup_count < 0 || p.popup_count > 10000) return bad("popup_count", "must be in 0..10000");
  if (!finite_range(p.popup_radius_min_cells, p.popup_radius_max_cells) || p.popup_radius_min_cells <= 0.0) {
    return bad("popup_radius_min_cells", "pop-up radii must satisfy 0 < min <= max");
  }
  if (!finite_range(p.popup_appear_min_s, p.popup_appear_max_s) || p.popup_appear_min_s < 0.0) {
    return bad("popup_appear_min_s", "pop-up times must satisfy 0 <= min <= max");
  }
  if (!(std::isfinite(p.k1) && p.k1 >= 0.0)) return bad("k1", "must be a finite number >= 0");
  if (!(std::isfinite(p.k2) && p.k2 >= 0.0)) return bad("k2", "must be a finite number >= 0");
  if (p.k1 == 0.0 && p.k2 == 0.0) return bad("k1", "k1 and k2 must not both be 0");
  return true;
}

Result<Scenario> generate(const GeneratorParams& p) {
  if (auto ok = validate(p); !ok) return ok.error();
  Rng rng(p.seed);
  const Grid grid(p.layout, p.rows, p.cols, p.spacing_m);
  Map map(grid);

  // Corner squares of side <= half the grid, so start and goal never coincide.
  const int corner_rows = std::max(1, static_cast<int>(p.rows * p.corner_fraction));
  const int corner_cols = std::max(1, static_cast<int>(p.cols * p.corner_fraction));
  const Cell start{rng.below(corner_rows), rng.below(corner_cols)};
  const Cell goal{p.rows - 1 - rng.below(corner_rows), p.cols - 1 - rng.below(corner_cols)};

  const double clear = p.clear_radius_cells * p.spacing_m;
  const auto protected_cell = [&](Cell c) {
    return distance(grid.center(c), grid.center(start)) <= clear || distance(grid.center(c), grid.center(goal)) <= clear ||
           c == start || c == goal;
  };
  const int target = static_cast<int>(std::ceil(p.obstacle_density * grid.cell_count()));
  int blocked = 0;
  // Bounded: if the protected disks leave too little room the density is simply not reached.
  const int max_blobs = std::max(1000, grid.cell_count());
  for (int blob = 0; blob < max_blobs && blocked < target; ++blob) {
    const Cell seed_cell{rng.below(p.rows), rng.below(p.cols)};
    const Vec2 c0 = grid.center(seed_cell);
    const double r = rng.uniform(p.blob_radius_min_cells, p.blob_radius_max_cells) * p.spacing_m;
    const int disks = 1 + rng.below(3);
    for (int k = 0; k < disks; ++k) {
      const Vec2 center = k == 0 ? c0 : c0 + unit_disk_point(rng) * r;
      const double radius = k == 0 ? r : r * rng.uniform(0.5, 0.9);
      for_cells_in_disk(grid, center, radius, [&](Cell cell) {
        if (map.is_free(cell) && !protected_cell(cell)) {
          map.set_obstacle(cell);
          ++blocked;
        }
      });
    }
  }
  if (!map.reachable(start, goal)) carve_corridor(map, start, goal);
  assert(map.is_free(start) && map.is_free(goal) && map.reachable(start, goal));

  Scenario s;
  s.name = p.name.empty() ? "random-" + std::to_string(p.rows) + "x" + std::to_string(p.cols) + "-s" + std::to_string(p.seed)
                          : p.name;
  s.map = std::move(map);
  s.start = start;
  s.goal = goal;
  s.weights = {p.k1, p.k2};
  s.source = "<generated>";

  const int decimals = length_decimals(p.spacing_m);
  constexpr DistKind kKinds[] = {DistKind::linear, DistKind::zigzag, DistKind::normal, DistKind::lognormal,
                                 DistKind::constant};
  const int first_kind = rng.below(5);
  for (int i = 0; i < p.threat_count; ++i) {
    ThreatZone z;
    z.name = "threat-" + std::to_string(i + 1);
    z.radius_m = positive_length(rng.uniform(p.threat_radius_min_cells, p.threat_radius_max_cells) * p.spacing_m, decimals);
    z.center_m = draw_center(rng, grid, start, goal, z.radius_m, decimals);
    z.cost_per_km = draw_distribution(rng, kKinds[(first_kind + i) % 5], p);
    s.threats.push_back(std::move(z));
  }
  for (int i = 0; i < p.popup_count; ++i) {
    Popup pop;
    pop.name = "popup-" + std::to_string(i + 1);
    pop.radius_m = positive_length(rng.uniform(p.popup_radius_min_cells, p.popup_radius_max_cells) * p.spacing_m, decimals);
    pop.center_m = draw_center(rng, grid, start, goal, pop.radius_m, decimals);
    pop.appear_s = round_to_decimals(rng.uniform(p.popup_appear_min_s, p.popup_appear_max_s), 1);
    s.popups.push_back(std::move(pop));
  }
  return s;
}

}  // namespace hexnav::scengen
