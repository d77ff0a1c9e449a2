#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/scenario.hpp"

namespace hexnav::viz {

// One cell path drawn over the map, through cell centres.
struct PathLayer {
  std::vector<Cell> cells;
  std::string label;     // legend text
  std::string color;     // CSS colour; empty = the palette colour for its index
  bool dashed = false;
  bool key_nodes = true;  // mark start, every turn, goal (section 5)
  double width_px = 2.5;
};

// A set of cells shaded over the map (e.g. the U-trap's pocket), with a legend entry.
struct CellLayer {
  std::vector<Cell> cells;
  std::string label;
  std::string color = "#E69F00";
  double opacity = 0.35;
};

// A flown trajectory in map metres (any points, not cell centres), drawn above the cell paths.
struct PolylineLayer {
  std::vector<Vec2> points_m;
  std::string label;  // legend text
  std::string color;  // CSS colour; empty = the palette colour after the cell paths'
  bool dashed = false;
  double width_px = 2.0;
};

// Points of interest along a flight (e.g. where the vehicle was when a pop-up appeared), as
// small filled circles, each with an optional text beside it.
struct MarkerLayer {
  std::vector<Vec2> points_m;
  std::vector<std::string> texts;  // texts[i] beside points_m[i]; missing or empty = none
  std::string label;               // legend text
  std::string color;               // CSS colour; empty = a palette colour
};

struct MapSvgOptions {
  std::string title;  // empty = the scenario name
  std::vector<PathLayer> paths;
  std::vector<CellLayer> cell_layers;  // drawn under threats and paths
  std::vector<PolylineLayer> polylines;  // above the cell paths
  std::vector<MarkerLayer> markers;      // above the polylines
  bool threats = true;
  bool popups = true;
  // Pop-ups drawn solid-edged, for pictures of a flight in which they did appear; dashed
  // (the default) says they are only scheduled.
  bool popups_as_appeared = false;
  // Outline every cell when the grid has at most this many cells; beyond it only obstacles
  // are drawn (a 300x300 map with outlines is tens of MB and unreadable anyway).
  int outline_cell_limit = 4096;
  // Draw obstacles cell by cell (exact hexagons) up to this many cells; beyond it as merged
  // per-row runs, which keeps a 300x300 picture to a few hundred kB.
  int exact_obstacle_limit = 16384;
  double max_map_px = 800.0;  // the map's longer side, in pixels
};

// Maps the map frame (metres, y north) onto SVG pixels (y down) for a picture of a grid.
class MapFrame {
 public:
  MapFrame(const Grid& grid, double max_map_px, double left_px, double top_px);

  Vec2 to_svg(Vec2 map_m) const;
  double scale() const { return scale_; }  // pixels per metre
  double map_width_px() const { return width_px_; }
  double map_height_px() const { return height_px_; }

 private:
  Vec2 min_m_;
  Vec2 max_m_;
  double scale_;
  double left_px_;
  double top_px_;
  double width_px_;
  double height_px_;
};

// The scenario's map as an SVG document: cells, obstacles (dark), threat zones (translucent
// disks labelled with name and E[cost per km]), pop-ups (dashed, or solid with
// popups_as_appeared; labelled with appear time), the paths with key nodes, the trajectories,
// the zones' and pop-ups' names above those, the markers, start and goal, title and legend.
// North is up.
// Elements carry classes tests rely on: cells, obstacles, cell-layer, threat, popup, path, key-node,
// trajectory, marker, marker-label, start, goal, legend.
std::string render_map_svg(const Scenario& scenario, const MapSvgOptions& options = {});

// The points of a polyline (SVG pixels) that are visible at `tolerance_px`: points closer than
// that to the last kept one are dropped, then Douglas-Peucker removes points within that
// distance of the simplified line. First and last points are always kept, so a 10^4-point flight
// log becomes a few hundred points without a visible change. Non-finite points are dropped.
std::vector<Vec2> decimate_polyline(std::span<const Vec2> points_px, double tolerance_px = 0.5);

// The i-th colour of the palette used for paths and series (colour-blind friendly, cycles).
std::string palette_color(std::size_t index);

}  // namespace hexnav::viz
