#include "hexnav/viz/svg.hpp"

#include <cassert>
#include <cmath>

#include <fmt/format.h>

namespace hexnav::viz {

std::string escape_xml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n') {
          break;
        }
        out += ch;
    }
  }
  return out;
}

std::string format_number(double value, int decimals) {
  if (!std::isfinite(value)) {
    return "0";  // a picture must stay valid even if a caller slips; never "inf" in an attribute
  }
  std::string s = fmt::format("{:.{}f}", value, decimals);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

SvgWriter::SvgWriter(double width_px, double height_px) : width_(width_px), height_(height_px) {}

void SvgWriter::append_style(const Style& style) {
  body_ += " fill=\"" + escape_xml(style.fill.empty() ? "none" : style.fill) + "\"";
  if (style.fill_opacity < 1.0) body_ += " fill-opacity=\"" + format_number(style.fill_opacity, 3) + "\"";
  if (!style.stroke.empty()) {
    body_ += " stroke=\"" + escape_xml(style.stroke) + "\"";
    body_ += " stroke-width=\"" + format_number(style.stroke_width, 2) + "\"";
    if (style.stroke_opacity < 1.0) {
      body_ += " stroke-opacity=\"" + format_number(style.stroke_opacity, 3) + "\"";
    }
    if (!style.dash.empty()) body_ += " stroke-dasharray=\"" + escape_xml(style.dash) + "\"";
  }
  if (!style.css_class.empty()) body_ += " class=\"" + escape_xml(style.css_class) + "\"";
}

void SvgWriter::rect(double x, double y, double w, double h, const Style& style) {
  body_ += "<rect x=\"" + format_number(x) + "\" y=\"" + format_number(y) + "\" width=\"" +
           format_number(w) + "\" height=\"" + format_number(h) + "\"";
  append_style(style);
  body_ += "/>\n";
}

void SvgWriter::circle(Vec2 center, double r, const Style& style) {
  body_ += "<circle cx=\"" + format_number(center.x) + "\" cy=\"" + format_number(center.y) +
           "\" r=\"" + format_number(r) + "\"";
  append_style(style);
  body_ += "/>\n";
}

void SvgWriter::line(Vec2 a, Vec2 b, const Style& style) {
  body_ += "<line x1=\"" + format_number(a.x) + "\" y1=\"" + format_number(a.y) + "\" x2=\"" +
           format_number(b.x) + "\" y2=\"" + format_number(b.y) + "\"";
  append_style(style);
  body_ += "/>\n";
}

namespace {
std::string points_attr(std::span<const Vec2> points, int decimals = 2) {
  std::string s;
  s.reserve(points.size() * 14);
  for (const Vec2& p : points) {
    if (!s.empty()) s += ' ';
    s += format_number(p.x, decimals);
    s += ',';
    s += format_number(p.y, decimals);
  }
  return s;
}
}  // namespace

void SvgWriter::polyline(std::span<const Vec2> points, const Style& style, int decimals) {
  body_ += "<polyline points=\"" + points_attr(points, decimals) + "\"";
  append_style(style);
  body_ += " stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n";
}

void SvgWriter::polygon(std::span<const Vec2> points, const Style& style) {
  body_ += "<polygon points=\"" + points_attr(points) + "\"";
  append_style(style);
  body_ += "/>\n";
}

void SvgWriter::path(std::string_view d, const Style& style) {
  body_ += "<path d=\"";
  body_ += escape_xml(d);
  body_ += "\"";
  append_style(style);
  body_ += "/>\n";
}

void SvgWriter::text(Vec2 at, std::string_view text, const TextStyle& style) {
  body_ += "<text x=\"" + format_number(at.x) + "\" y=\"" + format_number(at.y) +
           "\" font-size=\"" + format_number(style.size_px, 1) + "\" fill=\"" +
           escape_xml(style.fill) + "\" text-anchor=\"" + escape_xml(style.anchor) + "\"";
  if (style.bold) body_ += " font-weight=\"bold\"";
  if (style.halo) body_ += " stroke=\"white\" stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\"";
  if (!style.css_class.empty()) body_ += " class=\"" + escape_xml(style.css_class) + "\"";
  body_ += ">" + escape_xml(text) + "</text>\n";
}

void SvgWriter::title(std::string_view text) { body_ += "<title>" + escape_xml(text) + "</title>\n"; }

void SvgWriter::begin_group(std::string_view css_class) {
  ++open_groups_;
  if (css_class.empty()) {
    body_ += "<g>\n";
  } else {
    body_ += "<g class=\"" + escape_xml(css_class) + "\">\n";
  }
}

void SvgWriter::begin_clip_group(double x, double y, double w, double h) {
  ++open_groups_;
  const std::string id = "clip" + std::to_string(++clip_ids_);
  body_ += "<defs><clipPath id=\"" + id + "\"><rect x=\"" + format_number(x) + "\" y=\"" + format_number(y) +
           "\" width=\"" + format_number(w) + "\" height=\"" + format_number(h) + "\"/></clipPath></defs>\n";
  body_ += "<g clip-path=\"url(#" + id + ")\">\n";
}

void SvgWriter::end_group() {
  assert(open_groups_ > 0);
  --open_groups_;
  body_ += "</g>\n";
}

std::string SvgWriter::finish() const {
  assert(open_groups_ == 0);
  const std::string w = format_number(width_);
  const std::string h = format_number(height_);
  std::string doc;
  doc.reserve(body_.size() + 300);
  doc += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  doc += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
         "\" viewBox=\"0 0 " + w + " " + h + "\" font-family=\"sans-serif\">\n";
  doc += "<rect x=\"0\" y=\"0\" width=\"" + w + "\" height=\"" + h + "\" fill=\"white\"/>\n";
  doc += body_;
  doc += "</svg>\n";
  return doc;
}

void append_polygon_path(std::string& d, std::span<const Vec2> points) {
  bool first = true;
  for (const Vec2& p : points) {
    d += first ? 'M' : 'L';
    first = false;
    d += format_number(p.x);
    d += ' ';
    d += format_number(p.y);
  }
  if (!points.empty()) d += 'Z';
}

}  // namespace hexnav::viz
