#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/viz/chart_svg.hpp"
#include "hexnav/viz/map_svg.hpp"
#include "hexnav/viz/svg.hpp"

namespace {

using hexnav::Cell;
using hexnav::Grid;
using hexnav::Layout;
using hexnav::Map;
using hexnav::Scenario;

// A minimal well-formedness check: one root element, every tag closed in order, attributes
// quoted, no raw '<' or stray '&' in text or attribute values. Returns "" when fine.
std::string xml_error(const std::string& doc) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  int roots = 0;
  const auto check_entities = [](std::string_view s) -> bool {
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (s[k] == '<') return false;
      if (s[k] != '&') continue;
      const std::size_t semi = s.find(';', k);
      if (semi == std::string_view::npos) return false;
      const std::string_view ent = s.substr(k + 1, semi - k - 1);
      if (ent != "amp" && ent != "lt" && ent != "gt" && ent != "quot" && ent != "apos" &&
          !(ent.size() > 1 && ent[0] == '#')) {
        return false;
      }
    }
    return true;
  };
  while (i < doc.size()) {
    const std::size_t lt = doc.find('<', i);
    const std::string_view text(doc.data() + i, (lt == std::string::npos ? doc.size() : lt) - i);
    if (!check_entities(text)) return "bad text near offset " + std::to_string(i);
    if (stack.empty() && text.find_first_not_of(" \t\r\n") != std::string_view::npos) {
      return "text outside the root at " + std::to_string(i);
    }
    if (lt == std::string::npos) break;
    if (doc.compare(lt, 5, "<?xml") == 0) {
      const std::size_t end = doc.find("?>", lt);
      if (end == std::string::npos || lt != 0) return "bad XML declaration";
      i = end + 2;
      continue;
    }
    std::size_t k = lt + 1;
    const bool closing = k < doc.size() && doc[k] == '/';
    if (closing) ++k;
    const std::size_t name_start = k;
    while (k < doc.size() && (std::isalnum(static_cast<unsigned char>(doc[k])) || doc[k] == '-' || doc[k] == ':')) ++k;
    const std::string name = doc.substr(name_start, k - name_start);
    if (name.empty()) return "empty tag name at " + std::to_string(lt);
    bool self_closing = false;
    while (true) {
      while (k < doc.size() && std::isspace(static_cast<unsigned char>(doc[k]))) ++k;
      if (k >= doc.size()) return "unterminated tag " + name;
      if (doc[k] == '>') {
        ++k;
        break;
      }
      if (doc[k] == '/' && k + 1 < doc.size() && doc[k + 1] == '>') {
        self_closing = true;
        k += 2;
        break;
      }
      if (closing) return "attributes on a closing tag " + name;
      const std::size_t an = k;
      while (k < doc.size() && (std::isalnum(static_cast<unsigned char>(doc[k])) || doc[k] == '-' || doc[k] == ':')) ++k;
      if (k == an || k + 1 >= doc.size() || doc[k] != '=' || doc[k + 1] != '"') {
        return "bad attribute in " + name + " at " + std::to_string(k);
      }
      const std::size_t vend = doc.find('"', k + 2);
      if (vend == std::string::npos) return "unterminated attribute in " + name;
      if (!check_entities(std::string_view(doc).substr(k + 2, vend - k - 2))) {
        return "bad attribute value in " + name;
      }
      k = vend + 1;
    }
    if (closing) {
      if (stack.empty() || stack.back() != name) return "mismatched </" + name + ">";
      stack.pop_back();
    } else {
      if (stack.empty()) ++roots;
      if (!self_closing) stack.push_back(name);
    }
    i = k;
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return "expected one root element, got " + std::to_string(roots);
  return "";
}

int count(const std::string& s, const std::string& needle) {
  int n = 0;
  for (std::size_t p = s.find(needle); p != std::string::npos; p = s.find(needle, p + 1)) ++n;
  return n;
}

// Attribute `attr` of the first element carrying class="cls".
double attr_of_class(const std::string& doc, const std::string& cls, const std::string& attr) {
  const std::size_t c = doc.find("class=\"" + cls + "\"");
  REQUIRE(c != std::string::npos);
  const std::size_t open = doc.rfind('<', c);
  const std::string tag = doc.substr(open, doc.find('>', c) - open);
  std::smatch m;
  REQUIRE(std::regex_search(tag, m, std::regex(" " + attr + "=\"([-0-9.]+)\"")));
  return std::stod(m[1].str());
}

Scenario make_scenario(Layout layout, int rows, int cols) {
  Scenario s;
  s.name = "test-map";
  s.map = Map(Grid(layout, rows, cols, 1000.0));
  s.start = {0, 0};
  s.goal = {rows - 1, cols - 1};
  for (int r = 2; r < rows - 2; ++r) s.map.set_obstacle({r, cols / 2});
  hexnav::ThreatZone z;
  z.name = "radar <1> & \"co\"";
  z.center_m = {3000.0, 4000.0};
  z.radius_m = 1500.0;
  z.cost_per_km = hexnav::UncertainDistribution::constant(2.5);
  s.threats.push_back(z);
  s.popups.push_back({"sam-1", {6000.0, 2000.0}, 800.0, 40.0});
  return s;
}

std::vector<Cell> straight_then_up(int rows) {
  std::vector<Cell> cells;
  for (int c = 0; c <= 2; ++c) cells.push_back({0, c});
  // Along column 2 upwards in odd-r offsets is not a straight hex line, which is fine: this
  // only needs a path with turns, not a valid one.
  for (int r = 1; r < rows; ++r) cells.push_back({r, 2});
  return cells;
}

}  // namespace

TEST_CASE("escape_xml escapes the five XML specials and drops control characters", "[viz]") {
  CHECK(hexnav::viz::escape_xml("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  CHECK(hexnav::viz::escape_xml(std::string("x\x01y\tz", 5)) == "xy\tz");
  CHECK(hexnav::viz::escape_xml("plain-text_1.0") == "plain-text_1.0");
}

TEST_CASE("format_number trims trailing zeros and never prints inf", "[viz]") {
  CHECK(hexnav::viz::format_number(12.5) == "12.5");
  CHECK(hexnav::viz::format_number(3.0) == "3");
  CHECK(hexnav::viz::format_number(-0.001) == "0");
  CHECK(hexnav::viz::format_number(std::numeric_limits<double>::infinity()) == "0");
}

TEST_CASE("the XML checker itself rejects broken documents", "[viz]") {
  CHECK(xml_error("<svg><g></svg>") != "");
  CHECK(xml_error("<svg><text>a < b</text></svg>") != "");
  CHECK(xml_error("<svg a=\"x & y\"/>") != "");
  CHECK(xml_error("<svg/><svg/>") != "");
  CHECK(xml_error("<svg><g a=\"1\"/><text>a &amp; b</text></svg>") == "");
}

TEST_CASE("SvgWriter produces a well-formed document with escaped text", "[viz]") {
  hexnav::viz::SvgWriter svg(100, 50);
  svg.begin_group("g<1>");
  svg.text({1, 2}, "</svg> & more", hexnav::viz::TextStyle{});
  svg.circle({5, 5}, 2, hexnav::viz::Style{}.with_fill("red").with_css_class("dot"));
  svg.end_group();
  const std::string doc = svg.finish();
  CHECK(xml_error(doc) == "");
  CHECK(doc.find("&lt;/svg&gt; &amp; more") != std::string::npos);
  CHECK(count(doc, "</svg>") == 1);
}

TEST_CASE("render_map_svg draws obstacles, threats, pop-ups, paths and key nodes", "[viz]") {
  for (Layout layout : {Layout::hex, Layout::square8}) {
    const Scenario s = make_scenario(layout, 12, 12);
    hexnav::viz::MapSvgOptions o;
    o.title = "Title with <angle> & \"quotes\"";
    const std::vector<Cell> cells = straight_then_up(12);
    o.paths.push_back({cells, "ICACO & co", "", false, true, 2.5});
    o.paths.push_back({{{0, 0}, {1, 0}}, "optimum", "#000", true, false, 1.5});
    const std::string doc = hexnav::viz::render_map_svg(s, o);
    INFO(hexnav::to_string(layout));
    CHECK(xml_error(doc) == "");
    CHECK(count(doc, "class=\"obstacles\"") == 1);
    CHECK(count(doc, "class=\"cells\"") == 1);
    CHECK(count(doc, "class=\"threat\"") == 1);
    CHECK(count(doc, "class=\"popup\"") == 1);
    CHECK(count(doc, "class=\"path\"") == 2);
    CHECK(count(doc, "class=\"key-node\"") ==
          static_cast<int>(hexnav::key_nodes(s.map.grid(), cells).size()));
    CHECK(count(doc, "class=\"start\"") == 1);
    CHECK(count(doc, "class=\"goal\"") == 1);
    CHECK(doc.find("stroke-dasharray") != std::string::npos);
    CHECK(doc.find("Title with &lt;angle&gt; &amp; &quot;quotes&quot;") != std::string::npos);
    CHECK(doc.find("radar &lt;1&gt; &amp; &quot;co&quot; E=2.5") != std::string::npos);
    CHECK(doc.find("sam-1 @40 s") != std::string::npos);
    CHECK(doc.find("ICACO &amp; co") != std::string::npos);
    // Zone and pop-up names are drawn after (above) every path, so a path through a zone's
    // centre does not hide its name.
    CHECK(doc.find("class=\"threat-label\"") > doc.rfind("class=\"path\""));
    CHECK(doc.find("class=\"popup-label\"") > doc.rfind("class=\"key-node\""));
    // The first path's polyline has one point per cell.
    const std::size_t p = doc.find("class=\"path\"");
    const std::size_t open = doc.rfind("<polyline", p);
    const std::size_t q1 = doc.find("points=\"", open) + 8;
    const std::string pts = doc.substr(q1, doc.find('"', q1) - q1);
    CHECK(count(pts, ",") == static_cast<int>(cells.size()));
  }
}

TEST_CASE("render_map_svg puts north up", "[viz]") {
  const Scenario s = make_scenario(Layout::hex, 10, 10);  // start row 0, goal row 9
  const std::string doc = hexnav::viz::render_map_svg(s);
  const double start_y = attr_of_class(doc, "start", "cy");
  const double goal_y = attr_of_class(doc, "goal", "cy");
  const double start_x = attr_of_class(doc, "start", "cx");
  const double goal_x = attr_of_class(doc, "goal", "cx");
  CHECK(start_y > goal_y);  // row 0 is the bottom row
  CHECK(start_x < goal_x);

  const hexnav::viz::MapFrame frame(s.map.grid(), 500.0, 10.0, 20.0);
  const Grid& g = s.map.grid();
  const hexnav::Vec2 lo = frame.to_svg(g.min_corner_m());
  const hexnav::Vec2 hi = frame.to_svg(g.max_corner_m());
  CHECK(lo.x == Approx(10.0));
  CHECK(hi.y == Approx(20.0));  // the northern edge is at the top of the picture
  CHECK(lo.y == Approx(20.0 + frame.map_height_px()));
  CHECK(std::max(frame.map_width_px(), frame.map_height_px()) == Approx(500.0));
  const hexnav::Vec2 a = frame.to_svg(g.center({0, 0}));
  const hexnav::Vec2 b = frame.to_svg(g.center({0, 1}));
  CHECK(b.x - a.x == Approx(1000.0 * frame.scale()));
}

TEST_CASE("render_map_svg keeps a 300x300 map small", "[viz]") {
  Scenario s = make_scenario(Layout::hex, 300, 300);
  std::uint32_t state = 12345;
  for (int r = 0; r < 300; ++r) {
    for (int c = 0; c < 300; ++c) {
      state = state * 1664525u + 1013904223u;
      if ((state >> 24) < 77 && !(r == 0 && c == 0) && !(r == 299 && c == 299)) s.map.set_obstacle({r, c});
    }
  }
  const std::string doc = hexnav::viz::render_map_svg(s);
  CHECK(xml_error(doc) == "");
  CHECK(doc.find("class=\"cells\"") == std::string::npos);
  CHECK(doc.find("class=\"obstacles\"") != std::string::npos);
  CHECK(doc.size() < 2'500'000);
}

namespace {

// The points attribute of the first <polyline> carrying class="cls", as numbers.
std::vector<hexnav::Vec2> polyline_points(const std::string& doc, const std::string& cls) {
  const std::size_t c = doc.find("class=\"" + cls + "\"");
  REQUIRE(c != std::string::npos);
  const std::size_t open = doc.rfind("<polyline", c);
  REQUIRE(open != std::string::npos);
  const std::size_t q1 = doc.find("points=\"", open) + 8;
  std::string pts = doc.substr(q1, doc.find('"', q1) - q1);
  for (char& ch : pts) {
    if (ch == ',') ch = ' ';
  }
  std::istringstream in(pts);
  std::vector<hexnav::Vec2> out;
  double x = 0.0;
  double y = 0.0;
  while (in >> x >> y) out.push_back({x, y});
  return out;
}

// A flight around the map: 10^4 samples, mostly straight legs with a turn in between.
std::vector<hexnav::Vec2> flown(int samples) {
  std::vector<hexnav::Vec2> pts;
  for (int i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / (samples - 1);
    pts.push_back(t < 0.5 ? hexnav::Vec2{500.0 + t * 2.0 * 8000.0, 500.0}
                          : hexnav::Vec2{8500.0, 500.0 + (t - 0.5) * 2.0 * 8000.0});
  }
  return pts;
}

}  // namespace

TEST_CASE("decimate_polyline keeps first and last and drops what is not visible", "[viz]") {
  using hexnav::Vec2;
  std::vector<Vec2> line;
  for (int i = 0; i < 10000; ++i) line.push_back({10.0 + i * 0.07, 20.0 + i * 0.03});
  const auto kept = hexnav::viz::decimate_polyline(line, 0.5);
  REQUIRE(kept.size() >= 2);
  CHECK(kept.size() <= 3);
  CHECK(kept.front() == line.front());
  CHECK(kept.back() == line.back());

  // A corner survives; points on the legs do not.
  std::vector<Vec2> corner;
  for (int i = 0; i <= 1000; ++i) corner.push_back({i * 0.1, 0.0});
  for (int i = 1; i <= 1000; ++i) corner.push_back({100.0, i * 0.1});
  const auto c = hexnav::viz::decimate_polyline(corner, 0.5);
  REQUIRE(c.size() == 3);
  CHECK(c[1] == Vec2{100.0, 0.0});

  // Everything within the tolerance of the first point: the last is still kept.
  const std::vector<Vec2> tiny{{1.0, 1.0}, {1.1, 1.0}, {1.2, 1.1}};
  const auto t = hexnav::viz::decimate_polyline(tiny, 0.5);
  REQUIRE(t.size() == 2);
  CHECK(t.front() == tiny.front());
  CHECK(t.back() == tiny.back());

  // Non-finite samples (a log with gaps) are skipped, never printed.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec2> gaps{{nan, 0.0}, {0.0, 0.0}, {5.0, 5.0}, {nan, nan}};
  const auto g = hexnav::viz::decimate_polyline(gaps, 0.5);
  REQUIRE(g.size() == 2);
  CHECK(g.back() == Vec2{5.0, 5.0});
  CHECK(hexnav::viz::decimate_polyline(std::vector<Vec2>{}, 0.5).empty());
  CHECK(hexnav::viz::decimate_polyline(std::vector<Vec2>{{2.0, 3.0}}, 0.5).size() == 1);
}

TEST_CASE("render_map_svg draws trajectories and markers with legend entries", "[viz]") {
  const Scenario s = make_scenario(Layout::hex, 12, 12);
  hexnav::viz::MapSvgOptions o;
  o.paths.push_back({straight_then_up(12), "ICACO path", "", false, true, 2.5});
  hexnav::viz::PolylineLayer traj;
  traj.points_m = flown(10000);
  traj.label = "flown <IDWA> & \"co\"";
  traj.color = "#111";
  o.polylines.push_back(traj);
  hexnav::viz::PolylineLayer second;
  second.points_m = {{0.0, 0.0}, {3000.0, 3000.0}};
  second.dashed = true;
  o.polylines.push_back(second);
  hexnav::viz::MarkerLayer marks;
  marks.points_m = {{6000.0, 1500.0}, {7000.0, 3000.0}, {8000.0, 4000.0}, {11500.0, 6000.0}, {2000.0, 6000.0}};
  marks.texts = {"sam-1 @ 40 s", "", "x < y & z", "by the right edge"};  // the last point has none
  marks.label = "vehicle when a pop-up appeared";
  o.markers.push_back(marks);
  const std::string doc = hexnav::viz::render_map_svg(s, o);
  CHECK(xml_error(doc) == "");
  CHECK(count(doc, "class=\"trajectory\"") == 2);
  CHECK(count(doc, "class=\"marker\"") == 5);
  CHECK(count(doc, "class=\"marker-label\"") == 3);
  // A label that would run off the map into the legend goes left of its dot.
  const std::size_t edge = doc.find(">by the right edge<");
  REQUIRE(edge != std::string::npos);
  CHECK(doc.substr(doc.rfind("<text", edge), edge - doc.rfind("<text", edge)).find("text-anchor=\"end\"") != std::string::npos);
  const std::size_t left = doc.find(">sam-1 @ 40 s<");
  CHECK(doc.substr(doc.rfind("<text", left), left - doc.rfind("<text", left)).find("text-anchor=\"start\"") != std::string::npos);
  CHECK(doc.find("sam-1 @ 40 s") != std::string::npos);
  CHECK(doc.find("x &lt; y &amp; z") != std::string::npos);

  // Legend: one entry per layer, labels escaped, an unnamed layer numbered.
  const std::size_t legend = doc.find("class=\"legend\"");
  REQUIRE(legend != std::string::npos);
  const std::string tail = doc.substr(legend);
  CHECK(tail.find("flown &lt;IDWA&gt; &amp; &quot;co&quot;") != std::string::npos);
  CHECK(tail.find(">trajectory 2<") != std::string::npos);
  CHECK(tail.find(">vehicle when a pop-up appeared<") != std::string::npos);
  CHECK(tail.find(">ICACO path<") != std::string::npos);

  // Above the cell paths: painted later.
  CHECK(doc.find("class=\"trajectory\"") > doc.find("class=\"path\""));
  CHECK(doc.find("class=\"marker\"") > doc.find("class=\"trajectory\""));

  // 10^4 samples on two straight legs: corners only, first and last kept, 1 decimal.
  const hexnav::viz::MapFrame frame(s.map.grid(), o.max_map_px, 20.0, 62.0);
  const auto pts = polyline_points(doc, "trajectory");
  REQUIRE(pts.size() >= 3);
  CHECK(pts.size() <= 5);
  const hexnav::Vec2 first = frame.to_svg(traj.points_m.front());
  const hexnav::Vec2 last = frame.to_svg(traj.points_m.back());
  CHECK(pts.front().x == Approx(first.x).margin(0.051));
  CHECK(pts.front().y == Approx(first.y).margin(0.051));
  CHECK(pts.back().x == Approx(last.x).margin(0.051));
  CHECK(pts.back().y == Approx(last.y).margin(0.051));
  const std::size_t t0 = doc.find("class=\"trajectory\"");
  const std::size_t open = doc.rfind("<polyline", t0);
  const std::string element = doc.substr(open, t0 - open);
  CHECK_FALSE(std::regex_search(element, std::regex("[0-9]\\.[0-9]{2}")));
  CHECK(doc.size() < 60'000);
}

TEST_CASE("a wiggly 10^4-point trajectory stays small", "[viz]") {
  const Scenario s = make_scenario(Layout::hex, 12, 12);
  hexnav::viz::MapSvgOptions o;
  hexnav::viz::PolylineLayer traj;
  for (int i = 0; i < 10000; ++i) {
    const double t = i * 0.001;
    traj.points_m.push_back({500.0 + t * 1000.0, 5000.0 + 2000.0 * std::sin(t)});
  }
  o.polylines.push_back(traj);
  const std::string doc = hexnav::viz::render_map_svg(s, o);
  CHECK(xml_error(doc) == "");
  const auto pts = polyline_points(doc, "trajectory");
  CHECK(pts.size() >= 20);  // the curve is still drawn as a curve
  CHECK(pts.size() < 400);
}

TEST_CASE("pop-ups are dashed until drawn as appeared", "[viz]") {
  const Scenario s = make_scenario(Layout::hex, 12, 12);
  const auto popup_tag = [](const std::string& doc) {
    const std::size_t c = doc.find("class=\"popup\"");
    REQUIRE(c != std::string::npos);
    const std::size_t open = doc.rfind('<', c);
    return doc.substr(open, c - open);
  };
  hexnav::viz::MapSvgOptions o;
  const std::string planned = hexnav::viz::render_map_svg(s, o);
  CHECK(popup_tag(planned).find("stroke-dasharray") != std::string::npos);
  CHECK(planned.find("pop-up (appears at)") != std::string::npos);
  o.popups_as_appeared = true;
  const std::string flown_doc = hexnav::viz::render_map_svg(s, o);
  CHECK(xml_error(flown_doc) == "");
  CHECK(popup_tag(flown_doc).find("stroke-dasharray") == std::string::npos);
  CHECK(flown_doc.find("sam-1 @40 s") != std::string::npos);
  CHECK(flown_doc.find("pop-up (appeared at)") != std::string::npos);
}

TEST_CASE("render_line_chart_svg draws series, ticks, legend and breaks at inf", "[viz]") {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<hexnav::viz::Series> series(2);
  series[0].label = "ICACO <paper>";
  series[0].x = {1, 2, 3, 4, 5};
  series[0].y = {inf, 50, 45, 44, 44};
  series[1].label = "CACO";
  series[1].x = {1, 2, 3, 4, 5};
  series[1].y = {60, inf, 55, 52, 50};
  series[1].dashed = true;
  hexnav::viz::ChartOptions o;
  o.title = "Convergence & more";
  o.x_label = "iteration";
  o.y_label = "best cost F";
  const std::string doc = hexnav::viz::render_line_chart_svg(series, o);
  CHECK(xml_error(doc) == "");
  CHECK(doc.find("ICACO &lt;paper&gt;") != std::string::npos);
  CHECK(doc.find("Convergence &amp; more") != std::string::npos);
  // Series 0: one run of 4 points. Series 1: a lone point, then a run of 3.
  CHECK(count(doc, "<polyline") == 2);
  CHECK(count(doc, "class=\"series\"") == 3);
  CHECK(count(doc, "class=\"x-tick\"") >= 3);
  CHECK(count(doc, "class=\"y-tick\"") >= 3);
  CHECK(doc.find("inf") == std::string::npos);
  CHECK(doc.find("nan") == std::string::npos);

  const std::string empty = hexnav::viz::render_line_chart_svg({}, o);
  CHECK(xml_error(empty) == "");
}

TEST_CASE("render_line_chart_svg gives a flat chart distinct, readable y ticks", "[viz]") {
  // Every curve at the optimum from iteration 1 (the default preset's Fig. 6): the y ticks must
  // not all print the same number, and the line sits inside the frame, not on its edge.
  std::vector<hexnav::viz::Series> series(2);
  for (auto& s : series) {
    s.x = {1, 2, 3, 100};
    s.y = {41.642065, 41.642065, 41.642065, 41.642065};
  }
  series[0].label = "alpha = 1";
  series[1].label = "exact optimum";
  hexnav::viz::ChartOptions o;
  const std::string doc = hexnav::viz::render_line_chart_svg(series, o);
  CHECK(xml_error(doc) == "");
  const std::regex tick("class=\"y-tick\">([^<]*)</text>");
  std::vector<std::string> labels;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), tick); it != std::sregex_iterator(); ++it) {
    labels.push_back((*it)[1].str());
  }
  REQUIRE(labels.size() >= 3);
  for (std::size_t i = 1; i < labels.size(); ++i) CHECK(labels[i] != labels[i - 1]);
  for (const std::string& l : labels) CHECK(l.size() <= 6);  // e.g. "41.6", not "41.642065"
}

TEST_CASE("nice_ticks uses 1-2-5 steps covering the range", "[viz]") {
  CHECK(hexnav::viz::nice_ticks(0, 100, 5) == std::vector<double>{0, 20, 40, 60, 80, 100});
  const auto t = hexnav::viz::nice_ticks(41.3, 48.9, 6);
  REQUIRE(t.size() >= 3);
  CHECK(t.front() >= 41.3);
  CHECK(t.back() <= 48.9);
  CHECK(t[1] - t[0] == Approx(2.0));  // 7.6 / 6 = 1.27 rounds up to a step of 2
  CHECK(hexnav::viz::nice_ticks(5, 5, 4).size() >= 1);
}
