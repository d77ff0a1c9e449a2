#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "hexnav/common/vec2.hpp"

namespace hexnav::viz {

// Text and attribute values escaped for XML (& < > " '), so scenario names and labels can
// hold any character. Control characters other than tab/newline are dropped: XML 1.0 forbids them.
std::string escape_xml(std::string_view text);

// A number for an SVG attribute: fixed with `decimals`, trailing zeros trimmed ("12.5", "3").
std::string format_number(double value, int decimals = 2);

// How a shape is painted. Empty strings leave the attribute out (SVG default). Built with the
// with_* chain (Style{}.with_fill("red").with_css_class("x")): designated initialisers would
// trip -Wmissing-field-initializers at every call site.
struct Style {
  std::string fill = "none";
  std::string stroke;
  double stroke_width = 1.0;
  double fill_opacity = 1.0;
  double stroke_opacity = 1.0;
  std::string dash;       // stroke-dasharray, e.g. "6 4"
  std::string css_class;  // class attribute (tests and stylesheets find elements by it)

  Style with_fill(std::string v) const { Style s = *this; s.fill = std::move(v); return s; }
  Style with_stroke(std::string v) const { Style s = *this; s.stroke = std::move(v); return s; }
  Style with_stroke_width(double v) const { Style s = *this; s.stroke_width = v; return s; }
  Style with_fill_opacity(double v) const { Style s = *this; s.fill_opacity = v; return s; }
  Style with_stroke_opacity(double v) const { Style s = *this; s.stroke_opacity = v; return s; }
  Style with_dash(std::string v) const { Style s = *this; s.dash = std::move(v); return s; }
  Style with_css_class(std::string v) const { Style s = *this; s.css_class = std::move(v); return s; }
};

struct TextStyle {
  double size_px = 12.0;
  std::string fill = "#222";
  std::string anchor = "start";  // start | middle | end
  bool bold = false;
  bool halo = false;  // a white outline behind the glyphs, readable over dark obstacles
  std::string css_class;

  TextStyle with_halo(bool v) const { TextStyle s = *this; s.halo = v; return s; }
  TextStyle with_size_px(double v) const { TextStyle s = *this; s.size_px = v; return s; }
  TextStyle with_fill(std::string v) const { TextStyle s = *this; s.fill = std::move(v); return s; }
  TextStyle with_anchor(std::string v) const { TextStyle s = *this; s.anchor = std::move(v); return s; }
  TextStyle with_bold(bool v) const { TextStyle s = *this; s.bold = v; return s; }
  TextStyle with_css_class(std::string v) const { TextStyle s = *this; s.css_class = std::move(v); return s; }
};

// A minimal SVG document writer: elements are appended in paint order; coordinates are SVG
// pixels (y down). Callers that draw maps convert from the map frame first (map_svg.hpp).
class SvgWriter {
 public:
  SvgWriter(double width_px, double height_px);

  double width() const { return width_; }
  double height() const { return height_; }

  void rect(double x, double y, double w, double h, const Style& style);
  void circle(Vec2 center, double r, const Style& style);
  void line(Vec2 a, Vec2 b, const Style& style);
  // `decimals` of the coordinates: 1 keeps long trajectories small and is still sub-pixel.
  void polyline(std::span<const Vec2> points, const Style& style, int decimals = 2);
  void polygon(std::span<const Vec2> points, const Style& style);
  // A path element with raw path data (built with the helpers below, or by hand).
  void path(std::string_view d, const Style& style);
  void text(Vec2 at, std::string_view text, const TextStyle& style);
  void title(std::string_view text);  // <title> of the document (tooltips, accessibility)

  // <g> with an optional class; groups must be balanced (asserted in finish()).
  void begin_group(std::string_view css_class = {});
  // A group whose content is clipped to the rectangle (closed by end_group()).
  void begin_clip_group(double x, double y, double w, double h);
  void end_group();

  // The complete document. The writer can keep being used; finish() only renders.
  std::string finish() const;

 private:
  void append_style(const Style& style);
  double width_;
  double height_;
  int open_groups_ = 0;
  int clip_ids_ = 0;
  std::string body_;
};

// Path data "M x y L x y ... Z" for a closed polygon, appended to `d`.
void append_polygon_path(std::string& d, std::span<const Vec2> points);

}  // namespace hexnav::viz
