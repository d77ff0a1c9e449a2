#include "hexnav/viz/map_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "hexnav/common/path.hpp"
#include "hexnav/viz/svg.hpp"

namespace hexnav::viz {

namespace {

constexpr double kLeftPx = 20.0;
constexpr double kTopPx = 62.0;
constexpr double kBottomPx = 44.0;
constexpr double kLegendGapPx = 24.0;
constexpr const char* kObstacleFill = "#2f2f2f";
constexpr const char* kCellStroke = "#c8c8c8";
constexpr const char* kThreatColor = "#e4572e";
constexpr const char* kPopupColor = "#7b3fa0";
constexpr const char* kStartColor = "#1a9a3c";
constexpr const char* kGoalColor = "#f2c200";
// Half a pixel is below what a 2 px stroke can show; 1-decimal coordinates are finer still.
constexpr double kTrajectoryTolerancePx = 0.5;
constexpr int kTrajectoryDecimals = 1;

// A rough width of a label: SVG cannot measure text, so the legend box is sized from this.
double text_width_px(std::string_view s, double size_px) {
  return static_cast<double>(s.size()) * size_px * 0.58;
}

// The largest 1/2/5 x 10^k metres that is at most `limit_m`, for the scale bar.
double nice_length_m(double limit_m) {
  double p = std::pow(10.0, std::floor(std::log10(limit_m)));
  for (double f : {5.0, 2.0, 1.0}) {
    if (f * p <= limit_m) return f * p;
  }
  return p;
}

std::string format_length(double metres) {
  if (metres >= 1000.0) return format_number(metres / 1000.0, 2) + " km";
  return format_number(metres, 0) + " m";
}

void draw_cells(SvgWriter& svg, const Scenario& s, const MapFrame& frame, const MapSvgOptions& o) {
  const Grid& grid = s.map.grid();
  const Map& map = s.map;
  const double stroke_px = std::clamp(grid.spacing_m() * frame.scale() * 0.04, 0.3, 1.0);

  if (grid.cell_count() <= o.outline_cell_limit) {
    std::string d;
    if (grid.layout() == Layout::square8) {
      // Grid lines instead of one square per cell: same picture, a fraction of the size.
      const double h = grid.spacing_m() / 2.0;
      for (int r = 0; r <= grid.rows(); ++r) {
        const double y = grid.center({0, 0}).y - h + r * grid.spacing_m();
        const Vec2 a = frame.to_svg({grid.center({0, 0}).x - h, y});
        const Vec2 b = frame.to_svg({grid.center({0, grid.cols() - 1}).x + h, y});
        d += "M" + format_number(a.x) + " " + format_number(a.y) + "H" + format_number(b.x);
      }
      for (int c = 0; c <= grid.cols(); ++c) {
        const double x = grid.center({0, 0}).x - h + c * grid.spacing_m();
        const Vec2 a = frame.to_svg({x, grid.center({0, 0}).y - h});
        const Vec2 b = frame.to_svg({x, grid.center({grid.rows() - 1, 0}).y + h});
        d += "M" + format_number(a.x) + " " + format_number(a.y) + "V" + format_number(b.y);
      }
    } else {
      std::array<Vec2, 6> px{};
      for (int i = 0; i < grid.cell_count(); ++i) {
        const auto corners = grid.corners(grid.cell(i));
        for (int k = 0; k < grid.corner_count(); ++k) px[k] = frame.to_svg(corners[k]);
        append_polygon_path(d, std::span<const Vec2>(px.data(), grid.corner_count()));
      }
    }
    svg.path(d, Style{}.with_fill("none").with_stroke(kCellStroke).with_stroke_width(stroke_px).with_css_class("cells"));
  }

  std::string d;
  const bool exact = grid.layout() == Layout::hex && grid.cell_count() <= o.exact_obstacle_limit;
  if (exact) {
    std::array<Vec2, 6> px{};
    for (int i = 0; i < grid.cell_count(); ++i) {
      if (map.is_free(i)) continue;
      const auto corners = grid.corners(grid.cell(i));
      for (int k = 0; k < grid.corner_count(); ++k) px[k] = frame.to_svg(corners[k]);
      append_polygon_path(d, std::span<const Vec2>(px.data(), grid.corner_count()));
    }
  } else {
    // Per-row runs of obstacles as one rectangle each: exact for squares; for big hex maps a
    // band of one row pitch, indistinguishable at a few pixels per cell.
    const double half_w = grid.spacing_m() / 2.0;
    const double half_h = grid.layout() == Layout::hex ? grid.spacing_m() * std::sqrt(3.0) / 4.0
                                                        : grid.spacing_m() / 2.0;
    for (int r = 0; r < grid.rows(); ++r) {
      int c = 0;
      while (c < grid.cols()) {
        if (map.is_free(Cell{r, c})) {
          ++c;
          continue;
        }
        const int c0 = c;
        while (c < grid.cols() && !map.is_free(Cell{r, c})) ++c;
        const Vec2 lo = grid.center({r, c0});
        const Vec2 hi = grid.center({r, c - 1});
        const std::array<Vec2, 4> pts{frame.to_svg({lo.x - half_w, lo.y - half_h}),
                                      frame.to_svg({hi.x + half_w, lo.y - half_h}),
                                      frame.to_svg({hi.x + half_w, lo.y + half_h}),
                                      frame.to_svg({lo.x - half_w, lo.y + half_h})};
        append_polygon_path(d, pts);
      }
    }
  }
  if (!d.empty()) {
    svg.path(d, Style{}.with_fill(kObstacleFill).with_stroke(exact ? kObstacleFill : "").with_stroke_width(stroke_px).with_css_class("obstacles"));
  }
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = ab.dot(ab);
  if (l2 == 0.0) return distance(p, a);
  const double t = std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
  return distance(p, a + ab * t);
}

double marker_px(const Grid& grid, const MapFrame& frame) {
  return std::clamp(grid.spacing_m() * frame.scale() * 0.32, 3.0, 8.0);
}

void draw_start_goal(SvgWriter& svg, const Scenario& s, const MapFrame& frame) {
  const Grid& grid = s.map.grid();
  const double r = std::max(6.0, marker_px(grid, frame) * 1.3);  // findable even on a 300x300 map
  const Vec2 st = frame.to_svg(grid.center(s.start));
  svg.circle(st, r, Style{}.with_fill(kStartColor).with_stroke("white").with_stroke_width(1.5).with_css_class("start"));
  svg.text({st.x, st.y + r * 0.4}, "S",
           TextStyle{}.with_size_px(r * 1.2).with_fill("white").with_anchor("middle").with_bold(true));
  const Vec2 g = frame.to_svg(grid.center(s.goal));
  svg.circle(g, r, Style{}.with_fill(kGoalColor).with_stroke("black").with_stroke_width(1.5).with_css_class("goal"));
  svg.text({g.x, g.y + r * 0.4}, "G", TextStyle{}.with_size_px(r * 1.2).with_fill("black").with_anchor("middle").with_bold(true));
}

struct LegendEntry {
  enum class Kind { line, box, disk, dashed_disk, marker, dot, start, goal } kind;
  std::string label;
  std::string color;
  bool dashed = false;
  double opacity = 1.0;
};

void draw_legend(SvgWriter& svg, double x, double y, const std::vector<LegendEntry>& entries,
                 const std::vector<std::string>& notes) {
  constexpr double kRow = 20.0;
  constexpr double kFont = 12.0;
  double w = 0.0;
  for (const auto& e : entries) w = std::max(w, 34.0 + text_width_px(e.label, kFont));
  for (const auto& n : notes) w = std::max(w, text_width_px(n, 11.0));
  const double h = kRow * static_cast<double>(entries.size() + notes.size()) + 12.0;
  svg.begin_group("legend");
  svg.rect(x - 8, y - 14, w + 16, h, Style{}.with_fill("white").with_stroke("#999").with_stroke_width(0.8));
  double cy = y;
  for (const auto& e : entries) {
    const Vec2 mid{x + 12, cy - 4};
    switch (e.kind) {
      case LegendEntry::Kind::line:
        svg.line({x, mid.y}, {x + 24, mid.y},
                 Style{}.with_stroke(e.color).with_stroke_width(2.5).with_dash(e.dashed ? "6 4" : ""));
        break;
      case LegendEntry::Kind::box:
        svg.rect(x + 4, mid.y - 7, 16, 14, Style{}.with_fill(e.color).with_fill_opacity(e.opacity));
        break;
      case LegendEntry::Kind::disk:
        svg.circle(mid, 7, Style{}.with_fill(e.color).with_stroke(e.color).with_fill_opacity(0.25));
        break;
      case LegendEntry::Kind::dashed_disk:
        svg.circle(mid, 7, Style{}.with_fill(e.color).with_stroke(e.color).with_fill_opacity(0.1).with_dash("3 2"));
        break;
      case LegendEntry::Kind::marker:
        svg.rect(mid.x - 4, mid.y - 4, 8, 8, Style{}.with_fill("white").with_stroke("#222").with_stroke_width(1.5));
        break;
      case LegendEntry::Kind::dot:
        svg.circle(mid, 4.5, Style{}.with_fill(e.color).with_stroke("white").with_stroke_width(1.0));
        break;
      case LegendEntry::Kind::start:
        svg.circle(mid, 7, Style{}.with_fill(kStartColor).with_stroke("white"));
        break;
      case LegendEntry::Kind::goal:
        svg.circle(mid, 7, Style{}.with_fill(kGoalColor).with_stroke("black"));
        break;
    }
    svg.text({x + 32, cy}, e.label, TextStyle{}.with_size_px(kFont));
    cy += kRow;
  }
  for (const auto& n : notes) {
    svg.text({x, cy}, n, TextStyle{}.with_size_px(11.0).with_fill("#555"));
    cy += kRow;
  }
  svg.end_group();
}

}  // namespace

std::vector<Vec2> decimate_polyline(std::span<const Vec2> points_px, double tolerance_px) {
  const double tol = std::isfinite(tolerance_px) ? std::max(tolerance_px, 0.0) : 0.0;
  std::vector<Vec2> radial;
  radial.reserve(points_px.size());
  std::optional<Vec2> last;
  for (const Vec2& p : points_px) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    last = p;
    if (radial.empty() || distance(p, radial.back()) >= tol) radial.push_back(p);
  }
  if (!last) return {};
  if (!(radial.back() == *last)) radial.push_back(*last);
  if (radial.size() <= 2) return radial;

  // Douglas-Peucker with an explicit stack: a recursion could go 10^4 deep on a spiral.
  std::vector<std::uint8_t> keep(radial.size(), 0);
  keep.front() = 1;
  keep.back() = 1;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, radial.size() - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    double worst = -1.0;
    std::size_t at = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double d = segment_distance(radial[k], radial[i], radial[j]);
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (worst > tol) {
      keep[at] = 1;
      todo.push_back({i, at});
      todo.push_back({at, j});
    }
  }
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < radial.size(); ++k) {
    if (keep[k]) out.push_back(radial[k]);
  }
  return out;
}

std::string palette_color(std::size_t index) {
  // Okabe-Ito, without the yellow (invisible on white) and black (the obstacles).
  static constexpr std::array<const char*, 6> kColors{"#0072B2", "#D55E00", "#009E73",
                                                      "#CC79A7", "#E69F00", "#56B4E9"};
  return kColors[index % kColors.size()];
}

MapFrame::MapFrame(const Grid& grid, double max_map_px, double left_px, double top_px)
    : min_m_(grid.min_corner_m()), max_m_(grid.max_corner_m()), left_px_(left_px), top_px_(top_px) {
  const double w = max_m_.x - min_m_.x;
  const double h = max_m_.y - min_m_.y;
  scale_ = max_map_px / std::max(w, h);
  width_px_ = w * scale_;
  height_px_ = h * scale_;
}

Vec2 MapFrame::to_svg(Vec2 m) const {
  // North up: SVG's y grows downwards, the map's upwards.
  return {left_px_ + (m.x - min_m_.x) * scale_, top_px_ + (max_m_.y - m.y) * scale_};
}

std::string render_map_svg(const Scenario& s, const MapSvgOptions& o) {
  const Grid& grid = s.map.grid();
  const MapFrame frame(grid, o.max_map_px, kLeftPx, kTopPx);

  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < o.paths.size(); ++i) {
    const PathLayer& p = o.paths[i];
    legend.push_back({LegendEntry::Kind::line, p.label.empty() ? "path " + std::to_string(i + 1) : p.label,
                      p.color.empty() ? palette_color(i) : p.color, p.dashed});
  }
  for (std::size_t i = 0; i < o.polylines.size(); ++i) {
    const PolylineLayer& t = o.polylines[i];
    legend.push_back({LegendEntry::Kind::line, t.label.empty() ? "trajectory " + std::to_string(i + 1) : t.label,
                      t.color.empty() ? palette_color(o.paths.size() + i) : t.color, t.dashed});
  }
  for (std::size_t i = 0; i < o.markers.size(); ++i) {
    const MarkerLayer& m = o.markers[i];
    legend.push_back({LegendEntry::Kind::dot, m.label.empty() ? "markers " + std::to_string(i + 1) : m.label,
                      m.color.empty() ? palette_color(o.paths.size() + o.polylines.size() + i) : m.color});
  }
  legend.push_back({LegendEntry::Kind::box, "obstacle", kObstacleFill});
  for (const CellLayer& layer : o.cell_layers) {
    if (!layer.label.empty()) legend.push_back({LegendEntry::Kind::box, layer.label, layer.color, false, layer.opacity});
  }
  if (o.threats && !s.threats.empty()) legend.push_back({LegendEntry::Kind::disk, "threat zone (E[cost/km])", kThreatColor});
  if (o.popups && !s.popups.empty()) {
    legend.push_back(o.popups_as_appeared ? LegendEntry{LegendEntry::Kind::disk, "pop-up (appeared at)", kPopupColor}
                                          : LegendEntry{LegendEntry::Kind::dashed_disk, "pop-up (appears at)", kPopupColor});
  }
  if (!o.paths.empty()) legend.push_back({LegendEntry::Kind::marker, "key node", ""});
  legend.push_back({LegendEntry::Kind::start, "start", ""});
  legend.push_back({LegendEntry::Kind::goal, "goal", ""});
  const std::vector<std::string> notes{
      std::string(to_string(grid.layout())) + " " + std::to_string(grid.rows()) + " x " +
          std::to_string(grid.cols()) + ", spacing " + format_length(grid.spacing_m()),
      "F = " + format_number(s.weights.k1, 3) + " f + " + format_number(s.weights.k2, 3) + " C (km)",
      "north up"};

  double legend_w = 0.0;
  for (const auto& e : legend) legend_w = std::max(legend_w, 34.0 + text_width_px(e.label, 12.0));
  for (const auto& n : notes) legend_w = std::max(legend_w, text_width_px(n, 11.0));
  const double legend_h = 20.0 * static_cast<double>(legend.size() + notes.size()) + 12.0;
  const double legend_x = kLeftPx + frame.map_width_px() + kLegendGapPx + 8.0;
  const double width = legend_x + legend_w + 20.0;
  const double height = kTopPx + std::max(frame.map_height_px(), legend_h) + kBottomPx;

  SvgWriter svg(width, height);
  const std::string title = o.title.empty() ? s.name : o.title;
  svg.title(title);
  svg.text({kLeftPx, 28}, title, TextStyle{}.with_size_px(17.0).with_bold(true).with_css_class("title"));
  svg.text({kLeftPx, 48}, "scenario " + s.name, TextStyle{}.with_size_px(12.0).with_fill("#555"));

  draw_cells(svg, s, frame, o);

  for (const CellLayer& layer : o.cell_layers) {
    std::string d;
    std::array<Vec2, 6> px{};
    for (Cell c : layer.cells) {
      if (!grid.contains(c)) continue;
      const auto corners = grid.corners(c);
      for (int k = 0; k < grid.corner_count(); ++k) px[k] = frame.to_svg(corners[k]);
      append_polygon_path(d, std::span<const Vec2>(px.data(), grid.corner_count()));
    }
    if (!d.empty()) svg.path(d, Style{}.with_fill(layer.color).with_fill_opacity(layer.opacity).with_css_class("cell-layer"));
  }

  // Threat and pop-up disks may reach past the grid; the flight area ends at its edge.
  svg.begin_clip_group(kLeftPx, kTopPx, frame.map_width_px(), frame.map_height_px());
  if (o.threats) {
    svg.begin_group("threats");
    for (const ThreatZone& z : s.threats) {
      const Vec2 c = frame.to_svg(z.center_m);
      svg.circle(c, z.radius_m * frame.scale(),
                 Style{}.with_fill(kThreatColor).with_stroke(kThreatColor).with_stroke_width(1.2).with_fill_opacity(0.2).with_css_class("threat"));
    }
    svg.end_group();
  }
  if (o.popups) {
    svg.begin_group("popups");
    for (const Popup& p : s.popups) {
      const Vec2 c = frame.to_svg(p.center_m);
      const Style edge = o.popups_as_appeared ? Style{}.with_stroke_width(1.8).with_fill_opacity(0.16)
                                              : Style{}.with_stroke_width(1.5).with_fill_opacity(0.08).with_dash("6 4");
      svg.circle(c, p.radius_m * frame.scale(), edge.with_fill(kPopupColor).with_stroke(kPopupColor).with_css_class("popup"));
    }
    svg.end_group();
  }

  svg.end_group();

  const double mk = marker_px(grid, frame);
  for (std::size_t i = 0; i < o.paths.size(); ++i) {
    const PathLayer& p = o.paths[i];
    if (p.cells.empty()) continue;
    const std::string color = p.color.empty() ? palette_color(i) : p.color;
    std::vector<Vec2> pts;
    pts.reserve(p.cells.size());
    for (Cell c : p.cells) pts.push_back(frame.to_svg(grid.center(c)));
    svg.begin_group("path-layer");
    svg.polyline(pts, Style{}.with_fill("none").with_stroke(color).with_stroke_width(p.width_px).with_dash(p.dashed ? "7 5" : "").with_css_class("path"));
    if (p.key_nodes) {
      for (Cell k : key_nodes(grid, p.cells)) {
        const Vec2 c = frame.to_svg(grid.center(k));
        svg.rect(c.x - mk / 2, c.y - mk / 2, mk, mk,
                 Style{}.with_fill("white").with_stroke(color).with_stroke_width(1.5).with_css_class("key-node"));
      }
    }
    svg.end_group();
  }

  // Trajectories and markers are not clipped: a flight that leaves the grid should show it.
  for (std::size_t i = 0; i < o.polylines.size(); ++i) {
    const PolylineLayer& t = o.polylines[i];
    std::vector<Vec2> px;
    px.reserve(t.points_m.size());
    for (const Vec2& m : t.points_m) px.push_back(frame.to_svg(m));
    const std::vector<Vec2> kept = decimate_polyline(px, kTrajectoryTolerancePx);
    if (kept.empty()) continue;
    const std::string color = t.color.empty() ? palette_color(o.paths.size() + i) : t.color;
    svg.polyline(kept,
                 Style{}.with_fill("none").with_stroke(color).with_stroke_width(t.width_px).with_dash(t.dashed ? "5 4" : "").with_css_class("trajectory"),
                 kTrajectoryDecimals);
  }

  // The zones' and pop-ups' names go above the paths and trajectories, under the markers (with a
  // white halo), so no path crossing a zone's centre hides them; clipped like their disks.
  svg.begin_clip_group(kLeftPx, kTopPx, frame.map_width_px(), frame.map_height_px());
  svg.begin_group("labels");
  if (o.threats) {
    for (const ThreatZone& z : s.threats) {
      const Vec2 c = frame.to_svg(z.center_m);
      svg.text({c.x, c.y + 4}, z.name + " E=" + format_number(z.cost_per_km.expected_value(), 2),
               TextStyle{}.with_size_px(11.0).with_fill("#7a1f05").with_anchor("middle").with_halo(true).with_css_class("threat-label"));
    }
  }
  if (o.popups) {
    for (const Popup& p : s.popups) {
      const Vec2 c = frame.to_svg(p.center_m);
      svg.text({c.x, c.y + 4}, p.name + " @" + format_number(p.appear_s, 1) + " s",
               TextStyle{}.with_size_px(11.0).with_fill(kPopupColor).with_anchor("middle").with_halo(true).with_css_class("popup-label"));
    }
  }
  svg.end_group();
  svg.end_group();

  const double dot_px = std::max(3.5, mk * 0.55);
  for (std::size_t i = 0; i < o.markers.size(); ++i) {
    const MarkerLayer& m = o.markers[i];
    if (m.points_m.empty()) continue;
    const std::string color = m.color.empty() ? palette_color(o.paths.size() + o.polylines.size() + i) : m.color;
    svg.begin_group("marker-layer");
    for (std::size_t k = 0; k < m.points_m.size(); ++k) {
      const Vec2 c = frame.to_svg(m.points_m[k]);
      if (!std::isfinite(c.x) || !std::isfinite(c.y)) continue;
      svg.circle(c, dot_px, Style{}.with_fill(color).with_stroke("white").with_stroke_width(1.2).with_css_class("marker"));
      if (k < m.texts.size() && !m.texts[k].empty()) {
        // Above-right of the dot: level with it, the text would sit on the trajectory it marks.
        // Near the map's right edge it goes left instead, clear of the legend.
        const bool flip = c.x + dot_px + 2.0 + text_width_px(m.texts[k], 11.0) > kLeftPx + frame.map_width_px();
        svg.text({flip ? c.x - dot_px - 2.0 : c.x + dot_px + 2.0, c.y - dot_px - 2.0}, m.texts[k],
                 TextStyle{}.with_size_px(11.0).with_anchor(flip ? "end" : "start").with_halo(true).with_css_class("marker-label"));
      }
    }
    svg.end_group();
  }

  draw_start_goal(svg, s, frame);

  // Scale bar under the map.
  const double bar_m = nice_length_m((grid.max_corner_m().x - grid.min_corner_m().x) / 4.0);
  const double bar_y = kTopPx + frame.map_height_px() + 22.0;
  svg.line({kLeftPx, bar_y}, {kLeftPx + bar_m * frame.scale(), bar_y},
           Style{}.with_stroke("#222").with_stroke_width(2.0).with_css_class("scale-bar"));
  svg.text({kLeftPx + bar_m * frame.scale() + 6, bar_y + 4}, format_length(bar_m), TextStyle{}.with_size_px(11.0));

  draw_legend(svg, legend_x, kTopPx + 14.0, legend, notes);
  return svg.finish();
}

}  // namespace hexnav::viz
