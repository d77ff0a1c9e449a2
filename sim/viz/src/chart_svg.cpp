#include "hexnav/viz/chart_svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hexnav/viz/map_svg.hpp"
#include "hexnav/viz/svg.hpp"

namespace hexnav::viz {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double f : {1.0, 2.0, 5.0}) {
    if (f * p >= raw) {
      step = f * p;
      break;
    }
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    if (ticks.size() > 1000) break;  // guard against a degenerate step
  }
  return ticks;
}

namespace {

int tick_decimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = ticks[1] - ticks[0];
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
}

}  // namespace

std::string render_line_chart_svg(std::span<const Series> series, const ChartOptions& o) {
  constexpr double kLeft = 70.0;
  constexpr double kTop = 62.0;
  constexpr double kBottom = 56.0;
  double legend_w = 120.0;
  for (const Series& s : series) legend_w = std::max(legend_w, 44.0 + static_cast<double>(s.label.size()) * 12.0 * 0.58);
  const double kLegendW = legend_w;
  const double plot_w = std::max(100.0, o.width_px - kLeft - kLegendW - 20.0);
  const double plot_h = std::max(80.0, o.height_px - kTop - kBottom);

  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  double y_lo = x_lo;
  double y_hi = -x_lo;
  for (const Series& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  }
  if (!std::isfinite(x_lo)) {  // no data: an empty frame rather than a broken file
    x_lo = 0.0;
    x_hi = 1.0;
    y_lo = 0.0;
    y_hi = 1.0;
  }
  if (x_hi - x_lo < 1e-12) x_hi = x_lo + 1.0;
  {
    // A flat chart (every curve at the optimum from the first iteration) still needs a readable
    // axis: a span of 1e-9 gives ticks that all print the same number. Below a millionth of the
    // values' size, pad by 1 % of it (at least 0.5) instead.
    const double size = std::max(1.0, std::max(std::abs(y_lo), std::abs(y_hi)));
    const double margin =
        y_hi - y_lo <= 1e-6 * size ? std::max(0.5, 0.01 * size) : std::max(1e-9, (y_hi - y_lo) * 0.05);
    y_lo -= margin;
    y_hi += margin;
  }
  if (o.y_min) y_lo = *o.y_min;
  if (o.y_max) y_hi = *o.y_max;
  const std::vector<double> xt = nice_ticks(x_lo, x_hi, 8);
  const std::vector<double> yt = nice_ticks(y_lo, y_hi, 6);
  if (!o.y_min && !yt.empty()) y_lo = std::min(y_lo, yt.front());
  if (!o.y_max && !yt.empty()) y_hi = std::max(y_hi, yt.back());

  const auto px = [&](double x, double y) {
    return Vec2{kLeft + (x - x_lo) / (x_hi - x_lo) * plot_w, kTop + (y_hi - y) / (y_hi - y_lo) * plot_h};
  };

  SvgWriter svg(o.width_px, o.height_px);
  svg.title(o.title);
  svg.text({kLeft, 26}, o.title, TextStyle{}.with_size_px(16.0).with_bold(true).with_css_class("title"));

  svg.begin_group("axes");
  svg.rect(kLeft, kTop, plot_w, plot_h, Style{}.with_fill("none").with_stroke("#444").with_stroke_width(1.0));
  const int xd = tick_decimals(xt);
  for (double t : xt) {
    if (t < x_lo - 1e-9 || t > x_hi + 1e-9) continue;
    const Vec2 p = px(t, y_lo);
    svg.line({p.x, kTop}, {p.x, kTop + plot_h}, Style{}.with_stroke("#e3e3e3").with_stroke_width(0.8));
    svg.line({p.x, kTop + plot_h}, {p.x, kTop + plot_h + 5}, Style{}.with_stroke("#444"));
    svg.text({p.x, kTop + plot_h + 18}, format_number(t, xd), TextStyle{}.with_size_px(11.0).with_anchor("middle").with_css_class("x-tick"));
  }
  const int yd = tick_decimals(yt);
  for (double t : yt) {
    if (t < y_lo - 1e-9 || t > y_hi + 1e-9) continue;
    const Vec2 p = px(x_lo, t);
    svg.line({kLeft, p.y}, {kLeft + plot_w, p.y}, Style{}.with_stroke("#e3e3e3").with_stroke_width(0.8));
    svg.line({kLeft - 5, p.y}, {kLeft, p.y}, Style{}.with_stroke("#444"));
    svg.text({kLeft - 8, p.y + 4}, format_number(t, yd), TextStyle{}.with_size_px(11.0).with_anchor("end").with_css_class("y-tick"));
  }
  svg.text({kLeft + plot_w / 2, kTop + plot_h + 40}, o.x_label, TextStyle{}.with_size_px(12.0).with_anchor("middle"));
  // A rotated label needs a transform; SvgWriter keeps to plain elements, so the y label
  // sits above the axis instead.
  svg.text({kLeft - 8, kTop - 10}, o.y_label, TextStyle{}.with_size_px(12.0).with_anchor("start"));
  svg.end_group();

  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const std::string color = s.color.empty() ? palette_color(i) : s.color;
    const Style style = Style{}.with_fill("none").with_stroke(color).with_stroke_width(s.width_px).with_dash(s.dashed ? "6 4" : "").with_css_class("series");
    std::vector<Vec2> run;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const auto flush = [&] {
      if (run.size() >= 2) svg.polyline(run, style);
      else if (run.size() == 1) svg.circle(run[0], s.width_px, Style{}.with_fill(color).with_css_class("series"));
      run.clear();
    };
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        flush();
        continue;
      }
      // Values outside a caller-fixed y range are clamped to the frame's edge.
      run.push_back(px(s.x[k], std::clamp(s.y[k], y_lo, y_hi)));
    }
    flush();
  }

  svg.begin_group("legend");
  const double lx = kLeft + plot_w + 20.0;
  double ly = kTop + 10.0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const std::string color = s.color.empty() ? palette_color(i) : s.color;
    svg.line({lx, ly - 4}, {lx + 26, ly - 4},
             Style{}.with_stroke(color).with_stroke_width(std::max(1.0, s.width_px)).with_dash(s.dashed ? "6 4" : ""));
    svg.text({lx + 32, ly}, s.label, TextStyle{}.with_size_px(12.0));
    ly += 20.0;
  }
  svg.end_group();
  return svg.finish();
}

}  // namespace hexnav::viz
