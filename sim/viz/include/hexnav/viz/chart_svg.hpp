#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hexnav::viz {

// One line of a chart. Points whose y is not finite (e.g. +inf before any ant reached the
// goal) are gaps: the line breaks there.
struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string color;  // empty = palette colour for its index
  bool dashed = false;
  double width_px = 2.0;
};

struct ChartOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  double width_px = 760.0;
  double height_px = 460.0;
  std::optional<double> y_min;  // default: from the data, with a margin
  std::optional<double> y_max;
};

// A line chart (convergence curves, parameter studies): axes with ticks and labels, one
// polyline per series, legend, title.
std::string render_line_chart_svg(std::span<const Series> series, const ChartOptions& options);

// "Nice" tick positions covering [lo, hi] with about `target` ticks (steps of 1, 2, 5 x 10^k).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace hexnav::viz
