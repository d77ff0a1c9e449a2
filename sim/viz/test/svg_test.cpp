#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <regex>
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

TEST_CASE("nice_ticks uses 1-2-5 steps covering the range", "[viz]") {
  CHECK(hexnav::viz::nice_ticks(0, 100, 5) == std::vector<double>{0, 20, 40, 60, 80, 100});
  const auto t = hexnav::viz::nice_ticks(41.3, 48.9, 6);
  REQUIRE(t.size() >= 3);
  CHECK(t.front() >= 41.3);
  CHECK(t.back() <= 48.9);
  CHECK(t[1] - t[0] == Approx(2.0));  // 7.6 / 6 = 1.27 rounds up to a step of 2
  CHECK(hexnav::viz::nice_ticks(5, 5, 4).size() >= 1);
}
