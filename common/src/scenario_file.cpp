// Over 500 lines on purpose: the one parser of the scenario format (docs/scenarios.md). Every rule
// and its FILE:LINE error sits beside the node it reads; split across files, one format's rules
// would be in several places. Its own library (hexnav_scenario_file, with yaml-cpp): the tools that
// read scenario files link it, the services that receive a typed MissionRequest never do.
#include "hexnav/common/scenario_file.hpp"

#include "hexnav/common/param_table.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

namespace hexnav {
namespace {

constexpr int kMinCells = 2;
constexpr int kMaxCells = 4096;

// Validation runs many levels deep; an exception carries the first error up to parse_scenario,
// which turns it into an Error. It never leaves this file.
struct ParseFailure {
  int line;
  std::string what;
};

[[noreturn]] void fail(int line, std::string what) { throw ParseFailure{line, std::move(what)}; }

// A node with the line to blame for it and its dotted path in the file ("grid.rows").
// yaml-cpp gives an empty value (`key:`) the mark of the next token, so the key's line is kept
// and used instead.
struct Field {
  YAML::Node node;
  int line = 1;
  std::string path;
};

int node_line(const YAML::Node& node, int fallback) {
  if (!node.IsDefined() || node.IsNull() || node.Mark().line < 0) return fallback;
  return node.Mark().line + 1;
}

bool is_plain(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

// How a value looks in a message: `got 5000`, `got "abc"`, `got a list of 1 item`.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) {
    std::string s = node.Scalar();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return is_plain(node) ? s : "\"" + s + "\"";
  }
  if (node.IsSequence()) {
    const std::size_t n = node.size();
    return "a list of " + std::to_string(n) + (n == 1 ? " item" : " items");
  }
  return "a mapping";
}

std::string join(std::initializer_list<std::string_view> words) {
  std::string out;
  for (std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

// The entries of a YAML mapping, checked against the keys it may have: an unknown or repeated
// key is an error at the key's line (yaml-cpp itself keeps repeated keys silently).
class MappingFields {
 public:
  MappingFields(const Field& field, std::initializer_list<std::string_view> allowed) : field_(field) {
    const std::string where = field.path.empty() ? "at top level" : "in " + field.path;
    if (!field.node.IsMap()) {
      fail(field.line, (field.path.empty() ? std::string("the scenario") : field.path) +
                           " must be a mapping of " + join(allowed) + ", got " + describe(field.node));
    }
    for (const auto& kv : field.node) {
      const int key_line = node_line(kv.first, field.line);
      if (!kv.first.IsScalar()) fail(key_line, "keys " + where + " must be names, got " + describe(kv.first));
      const std::string key = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        fail(key_line, "unknown key '" + key + "' " + where + "; expected one of " + join(allowed));
      }
      for (const auto& e : entries_) {
        if (e.key == key) {
          fail(key_line, "duplicate key '" + key + "' " + where + " (first given on line " +
                             std::to_string(e.key_line) + ")");
        }
      }
      entries_.push_back({key, key_line, kv.second});
    }
  }

  // The value of `key`, or nullopt when absent. With null_is_absent, `key:` with no value
  // counts as absent (for optional lists and sections).
  std::optional<Field> get(std::string_view key, bool null_is_absent = false) const {
    for (const auto& e : entries_) {
      if (e.key != key) continue;
      if (null_is_absent && e.value.IsNull()) return std::nullopt;
      return Field{e.value, node_line(e.value, e.key_line), child_path(key)};
    }
    return std::nullopt;
  }

  Field require(std::string_view key) const {
    if (auto f = get(key)) return *f;
    fail(field_.line, child_path(key) + " is required");
  }

 private:
  struct Entry {
    std::string key;
    int key_line;
    YAML::Node value;
  };

  std::string child_path(std::string_view key) const {
    return field_.path.empty() ? std::string(key) : field_.path + "." + std::string(key);
  }

  Field field_;
  std::vector<Entry> entries_;
};

// A plain YAML number. YAML's .inf/.nan come back as inf/nan so the caller can say "finite";
// quoted strings, hex and anything with trailing text are not numbers.
std::optional<double> as_number(const YAML::Node& node) {
  if (!is_plain(node)) return std::nullopt;
  std::string_view s = node.Scalar();
  double sign = 1.0;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    sign = s.front() == '-' ? -1.0 : 1.0;
    s.remove_prefix(1);
  }
  if (s == ".inf" || s == ".Inf" || s == ".INF") return sign * std::numeric_limits<double>::infinity();
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '.')) return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (ptr != s.data() + s.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return sign * std::numeric_limits<double>::infinity();
  if (ec != std::errc()) return std::nullopt;
  return sign * v;
}

std::optional<long long> as_integer(const YAML::Node& node) {
  if (!is_plain(node)) return std::nullopt;
  std::string_view s = node.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// A finite number satisfying ok(); otherwise "PATH must be EXPECTED, got X".
template <typename Pred>
double read_number(const Field& f, std::string_view expected, Pred ok) {
  const auto v = as_number(f.node);
  if (!v || !std::isfinite(*v) || !ok(*v)) fail(f.line, f.path + " must be " + std::string(expected) + ", got " + describe(f.node));
  return *v;
}

int read_int_in(const Field& f, int lo, int hi) {
  const auto v = as_integer(f.node);
  if (!v || *v < lo || *v > hi) {
    fail(f.line, f.path + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                     describe(f.node));
  }
  return static_cast<int>(*v);
}

std::string read_string(const Field& f, std::string_view expected) {
  if (!f.node.IsScalar() || f.node.Scalar().empty()) {
    fail(f.line, f.path + " must be " + std::string(expected) + ", got " + describe(f.node));
  }
  return f.node.Scalar();
}

bool is_name_char(char ch) {
  return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-';
}

bool is_scenario_name(std::string_view s) { return !s.empty() && std::all_of(s.begin(), s.end(), is_name_char); }


Cell read_cell(const Field& f, const Grid& grid) {
  const std::string expected = f.path + " must be [row, col] with two integers, got ";
  if (!f.node.IsSequence() || f.node.size() != 2) fail(f.line, expected + describe(f.node));
  const auto r = as_integer(f.node[0]);
  const auto c = as_integer(f.node[1]);
  if (!r || !c) fail(f.line, expected + "[" + describe(f.node[0]) + ", " + describe(f.node[1]) + "]");
  if (*r < 0 || *r >= grid.rows() || *c < 0 || *c >= grid.cols()) {
    fail(f.line, f.path + " [" + std::to_string(*r) + ", " + std::to_string(*c) + "] is off the grid; rows are 0.." +
                     std::to_string(grid.rows() - 1) + ", cols 0.." + std::to_string(grid.cols() - 1));
  }
  return {static_cast<int>(*r), static_cast<int>(*c)};
}

Vec2 read_point(const Field& f) {
  const std::string expected = f.path + " must be [x, y], two finite numbers in metres, got ";
  if (!f.node.IsSequence() || f.node.size() != 2) fail(f.line, expected + describe(f.node));
  const auto x = as_number(f.node[0]);
  const auto y = as_number(f.node[1]);
  if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) {
    fail(f.line, expected + "[" + describe(f.node[0]) + ", " + describe(f.node[1]) + "]");
  }
  return {*x, *y};
}

double read_radius(const MappingFields& m) {
  return read_number(m.require("radius_m"), "a finite number > 0 (metres)", [](double v) { return v > 0.0; });
}

template <typename ReadItem>
void read_list(const Field& f, std::string_view what, ReadItem read_item) {
  if (!f.node.IsSequence()) fail(f.line, f.path + " must be a list of " + std::string(what) + ", got " + describe(f.node));
  for (std::size_t i = 0; i < f.node.size(); ++i) {
    const YAML::Node item = f.node[i];
    read_item(Field{item, node_line(item, f.line), f.path + "[" + std::to_string(i) + "]"});
  }
}

// The geodetic frame of the scenario being read, when it has an origin (set before any point
// that may be given as {lat_deg, lon_deg} is read).
struct GeoContext {
  std::optional<GeoFrame> frame;
  int origin_line = 0;
};

// {lat_deg: .., lon_deg: ..}: latitude in [-90, 90], longitude in [-180, 180].
std::pair<double, double> read_lat_lon(const Field& f) {
  const MappingFields m(f, {"lat_deg", "lon_deg"});
  const Field lf = m.require("lat_deg");
  const Field of = m.require("lon_deg");
  const double lat = read_number(lf, "a finite number in -90..90 (degrees)", [](double v) { return v >= -90.0 && v <= 90.0; });
  const double lon = read_number(of, "a finite number in -180..180 (degrees)", [](double v) { return v >= -180.0 && v <= 180.0; });
  return {lat, lon};
}

// A map point written [x, y] (metres) or, with an origin, {lat_deg, lon_deg}.
Vec2 read_map_point(const Field& f, const GeoContext& geo, bool* was_geo = nullptr) {
  if (was_geo) *was_geo = f.node.IsMap();
  if (!f.node.IsMap()) return read_point(f);
  if (!geo.frame) {
    fail(f.line, f.path + " must be [x, y], two finite numbers in metres, got a mapping (a {lat_deg, lon_deg} point "
                          "needs the scenario's origin:, which it has none of)");
  }
  const auto [lat, lon] = read_lat_lon(f);
  return geo.frame->to_map(lat, lon);
}

std::string metres_text(Vec2 p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.1f, %.1f] m", p.x, p.y);
  return buf;
}

// A {lat_deg, lon_deg} point must lie on the grid's area (a point far off it is most often a
// wrong origin or a swapped latitude/longitude).
void check_on_grid(const Field& f, Vec2 p, const Grid& grid) {
  const Vec2 lo = grid.min_corner_m(), hi = grid.max_corner_m();
  if (!(p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y)) {
    char span[160];
    std::snprintf(span, sizeof span, "x %.1f..%.1f m, y %.1f..%.1f m", lo.x, hi.x, lo.y, hi.y);
    fail(f.line, f.path + " lies outside the grid: it is at " + metres_text(p) + " of the map frame, the grid spans " + span);
  }
}

// A cell written [row, col] or, with an origin, as the {lat_deg, lon_deg} point in it.
Cell read_cell_or_point(const Field& f, const Grid& grid, const GeoContext& geo) {
  if (!f.node.IsMap()) return read_cell(f, grid);
  if (!geo.frame) {
    fail(f.line, f.path + " must be [row, col] with two integers, got a mapping (a {lat_deg, lon_deg} point "
                          "needs the scenario's origin:, which it has none of)");
  }
  const Vec2 p = read_map_point(f, geo);
  const std::optional<Cell> c = grid.cell_at(p);
  if (!c) {
    check_on_grid(f, p, grid);
    fail(f.line, f.path + " lies outside the grid's cells (at " + metres_text(p) + " of the map frame)");
  }
  return *c;
}

// A threat or pop-up centre: [x, y] anywhere, or {lat_deg, lon_deg} on the grid.
Vec2 read_center(const Field& f, const Grid& grid, const GeoContext& geo) {
  bool was_geo = false;
  const Vec2 p = read_map_point(f, geo, &was_geo);
  if (was_geo) check_on_grid(f, p, grid);
  return p;
}

GeoOrigin read_origin(const Field& f) {
  const MappingFields m(f, {"lat_deg", "lon_deg", "alt_m", "at_m", "flight_alt_m"});
  GeoOrigin o;
  o.point.lat_deg = read_number(m.require("lat_deg"), "a finite number in -90..90 (degrees)",
                                [](double v) { return v >= -90.0 && v <= 90.0; });
  o.point.lon_deg = read_number(m.require("lon_deg"), "a finite number in -180..180 (degrees)",
                                [](double v) { return v >= -180.0 && v <= 180.0; });
  if (const auto af = m.get("alt_m")) {
    o.point.alt_m = read_number(*af, "a finite number in -1000..100000 (metres above the WGS84 ellipsoid)",
                                [](double v) { return v >= -1000.0 && v <= 100000.0; });
  }
  if (const auto pf = m.get("at_m")) o.at_m = read_point(*pf);
  if (const auto hf = m.get("flight_alt_m")) {
    o.flight_alt_m = read_number(*hf, "a finite number >= 0 (metres above the origin)", [](double v) { return v >= 0.0 && v <= 100000.0; });
  }
  return o;
}

// A closed ring of [x, y] or {lat_deg, lon_deg} points (docs/scenarios.md#geofences).
std::vector<Vec2> read_ring(const Field& f, const GeoContext& geo) {
  if (!f.node.IsSequence()) fail(f.line, f.path + " must be a closed ring: a list of points ([x, y] or {lat_deg, lon_deg}), got " + describe(f.node));
  std::vector<Vec2> ring;
  bool geo_points = false;
  for (std::size_t i = 0; i < f.node.size(); ++i) {
    const YAML::Node item = f.node[i];
    bool was_geo = false;
    ring.push_back(read_map_point({item, node_line(item, f.line), f.path + "[" + std::to_string(i) + "]"}, geo, &was_geo));
    geo_points = geo_points || was_geo;
  }
  // lat/lon rings close on the same lat/lon: the converted points are then equal too.
  if (const Result<void> ok = check_ring(ring); !ok.ok()) fail(f.line, f.path + ": " + ok.error().what);
  return ring;
}

void add_fence(Scenario& s, Fence fence, const Field& f) {
  const std::vector<Cell> cells = blocked_cells(s.map.grid(), fence);
  if (!fence.inclusion && cells.empty()) {
    fail(f.line, f.path + " lies outside the grid: it blocks no cell");
  }
  for (Cell c : cells) s.map.set_obstacle(c);
  s.fences.push_back(std::move(fence));
}

void read_fences(const MappingFields& top, Scenario& s, const GeoContext& geo) {
  if (const auto af = top.get("flight_area", true)) {
    Fence fence;
    fence.inclusion = true;
    fence.ring_m = read_ring(*af, geo);
    add_fence(s, std::move(fence), *af);
  }
  if (const auto pf = top.get("obstacle_polygons", true)) {
    read_list(*pf, "closed rings", [&](const Field& item) {
      Fence fence;
      fence.ring_m = read_ring(item, geo);
      add_fence(s, std::move(fence), item);
    });
  }
  if (const auto cf = top.get("obstacle_circles", true)) {
    read_list(*cf, "circles ({center, radius_m})", [&](const Field& item) {
      const MappingFields m(item, {"center", "radius_m"});
      Fence fence;
      fence.shape = Fence::Shape::circle;
      fence.center_m = read_map_point(m.require("center"), geo);
      fence.radius_m = read_radius(m);
      add_fence(s, std::move(fence), item);
    });
  }
}

struct GridPart {
  Map map;
  std::optional<std::pair<Cell, int>> start_mark;  // 'S' in the picture, with its line
  std::optional<std::pair<Cell, int>> goal_mark;
};

// The picture: `rows` lines of `cols` characters, the first line the top row. For a literal
// block (`map: |`) each picture line's own file line is known and blamed; for other scalar
// styles only the node's line is.
void read_picture(const Field& f, std::string_view text, GridPart& part) {
  const Grid& grid = part.map.grid();
  const std::string expected = "a block of " + std::to_string(grid.rows()) + " lines of " +
                               std::to_string(grid.cols()) + " characters (map: |)";
  if (!f.node.IsScalar()) fail(f.line, f.path + " must be " + expected + ", got " + describe(f.node));
  const auto pos = static_cast<std::size_t>(std::max(0, f.node.Mark().pos));
  const bool literal = pos < text.size() && text[pos] == '|';
  const auto line_of_row_text = [&](int i) { return literal ? f.line + 1 + i : f.line; };

  // A literal block ends with one newline (clip); the lines are what lies between newlines.
  std::string_view s = f.node.Scalar();
  std::vector<std::string_view> lines;
  if (!s.empty()) {
    if (s.back() == '\n') s.remove_suffix(1);
    for (;;) {
      const std::size_t nl = s.find('\n');
      std::string_view line = s.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      lines.push_back(line);
      if (nl == std::string_view::npos) break;
      s.remove_prefix(nl + 1);
    }
  }
  if (static_cast<int>(lines.size()) != grid.rows()) {
    fail(f.line, f.path + " has " + std::to_string(lines.size()) + " lines, expected " + std::to_string(grid.rows()) +
                     " (grid.rows)");
  }
  for (int i = 0; i < grid.rows(); ++i) {
    const std::string_view line = lines[static_cast<std::size_t>(i)];
    const int row = grid.rows() - 1 - i;
    const int file_line = line_of_row_text(i);
    const std::string where = f.path + " line " + std::to_string(i + 1) + " (row " + std::to_string(row) + ")";
    if (static_cast<int>(line.size()) != grid.cols()) {
      fail(file_line, where + " has " + std::to_string(line.size()) + " characters, expected " +
                          std::to_string(grid.cols()) + " (grid.cols)");
    }
    for (int col = 0; col < grid.cols(); ++col) {
      const char ch = line[static_cast<std::size_t>(col)];
      const Cell cell{row, col};
      switch (ch) {
        case '.':
          break;
        case '#':
          part.map.set_obstacle(cell);
          break;
        case 'S':
        case 'G': {
          auto& mark = ch == 'S' ? part.start_mark : part.goal_mark;
          if (mark) {
            fail(file_line, where + " has a second '" + std::string(1, ch) + "' at col " + std::to_string(col) +
                                " (the first is at " + to_string(mark->first) + ")");
          }
          mark = std::pair{cell, file_line};
          break;
        }
        default: {
          const bool printable = std::isprint(static_cast<unsigned char>(ch)) != 0;
          fail(file_line, where + " col " + std::to_string(col) + ": unexpected character " +
                              (printable ? "'" + std::string(1, ch) + "'" : std::string("(code ") +
                                               std::to_string(static_cast<unsigned char>(ch)) + ")") +
                              "; expected '.' (free), '#' (obstacle), 'S' (start) or 'G' (goal)");
        }
      }
    }
  }
}

GridPart read_grid(const Field& f, std::string_view text) {
  const MappingFields m(f, {"layout", "rows", "cols", "spacing_m", "map", "obstacles"});
  Layout layout = Layout::hex;
  if (const auto lf = m.get("layout")) {
    const std::string s = read_string(*lf, "hex or square8");
    if (s == "hex") {
      layout = Layout::hex;
    } else if (s == "square8") {
      layout = Layout::square8;
    } else {
      fail(lf->line, lf->path + " must be hex or square8, got " + describe(lf->node));
    }
  }
  const int rows = read_int_in(m.require("rows"), kMinCells, kMaxCells);
  const int cols = read_int_in(m.require("cols"), kMinCells, kMaxCells);
  const double spacing =
      read_number(m.require("spacing_m"), "a finite number > 0 (metres between adjacent centres)",
                  [](double v) { return v > 0.0; });
  GridPart part{Map(Grid(layout, rows, cols, spacing)), std::nullopt, std::nullopt};
  if (const auto pf = m.get("map", true)) read_picture(*pf, text, part);
  if (const auto of = m.get("obstacles", true)) {
    if (!of->node.IsSequence()) fail(of->line, of->path + " must be a list of [row, col], got " + describe(of->node));
    for (std::size_t i = 0; i < of->node.size(); ++i) {
      const YAML::Node item = of->node[i];
      const Cell c = read_cell({item, node_line(item, of->line), of->path + "[" + std::to_string(i) + "]"}, part.map.grid());
      part.map.set_obstacle(c);
    }
  }
  return part;
}

CostWeights read_cost(const Field& f) {
  const MappingFields m(f, {"k1", "k2"});
  CostWeights w;
  const auto non_negative = [](double v) { return v >= 0.0; };
  if (const auto k1 = m.get("k1")) w.k1 = read_number(*k1, "a finite number >= 0", non_negative);
  if (const auto k2 = m.get("k2")) w.k2 = read_number(*k2, "a finite number >= 0", non_negative);
  if (w.k1 == 0.0 && w.k2 == 0.0) fail(f.line, "cost.k1 and cost.k2 are both 0; at least one must be > 0");
  return w;
}

UncertainDistribution read_distribution(const Field& f) {
  const MappingFields m(f, {"dist", "params"});
  const Field df = m.require("dist");
  const char* kinds = "linear, zigzag, normal, lognormal or constant";
  const std::string name = read_string(df, kinds);
  const auto kind = dist_kind_from_string(name);
  if (!kind) fail(df.line, df.path + " must be " + std::string(kinds) + ", got " + describe(df.node));
  const Field pf = m.require("params");
  if (!pf.node.IsSequence()) fail(pf.line, pf.path + " must be a list of numbers, got " + describe(pf.node));
  std::vector<double> params;
  for (std::size_t i = 0; i < pf.node.size(); ++i) {
    const auto v = as_number(pf.node[i]);
    if (!v || !std::isfinite(*v)) {
      fail(pf.line, pf.path + "[" + std::to_string(i) + "] must be a finite number, got " + describe(pf.node[i]));
    }
    params.push_back(*v);
  }
  auto dist = UncertainDistribution::make(*kind, params);
  if (!dist) fail(pf.line, pf.path + ": " + dist.error().to_string());
  return *dist;
}

// Threat and pop-up names must be unique across both lists: messages and pictures name them.
class NameRegistry {
 public:
  std::string add(const Field& f) {
    std::string name = read_string(f, "a non-empty name");
    if (std::any_of(name.begin(), name.end(), [](char ch) { return std::iscntrl(static_cast<unsigned char>(ch)); })) {
      fail(f.line, f.path + " must not contain control characters");
    }
    const auto [it, inserted] = used_.emplace(name, f.path);
    if (!inserted) fail(f.line, f.path + " '" + name + "' is already used by " + it->second);
    return name;
  }

 private:
  std::map<std::string, std::string> used_;
};

Scenario read_scenario(const YAML::Node& root, std::string_view text, std::string_view source_name) {
  const MappingFields top(Field{root, node_line(root, 1), ""},
                          {"name", "grid", "start", "goal", "vehicles", "fleet", "cost", "threats", "popups", "uav", "true_vehicle",
                           "origin", "flight_area", "obstacle_polygons", "obstacle_circles"});
  const Field nf = top.require("name");
  const std::string name = read_string(nf, "a name of letters, digits, '_', '.' and '-'");
  if (!is_scenario_name(name)) {
    fail(nf.line, "name must be letters, digits, '_', '.' and '-' only ([A-Za-z0-9_.-]+), got " + describe(nf.node));
  }

  GridPart grid_part = read_grid(top.require("grid"), text);
  Scenario s;
  s.name = name;
  s.source = std::string(source_name);
  s.map = std::move(grid_part.map);
  const Grid& grid = s.map.grid();

  GeoContext geo;
  if (const auto of = top.get("origin", true)) {
    s.origin = read_origin(*of);
    geo.frame.emplace(*s.origin);
    geo.origin_line = of->line;
  }
  read_fences(top, s, geo);

  const auto check_mark = [](const std::optional<std::pair<Cell, int>>& mark, char ch, const Field& f, Cell c) {
    if (mark && mark->first != c) {
      fail(mark->second, "grid.map puts '" + std::string(1, ch) + "' at " + to_string(mark->first) + " but " + f.path +
                             " is " + to_string(c) + " (line " + std::to_string(f.line) + ")");
    }
  };
  // A start/goal pair: free cells, distinct, the goal reachable. `what` names them in messages.
  const auto check_pair = [&s](const Field& sf, const Field& gf, Cell start, Cell goal, const std::string& what) {
    if (!s.map.is_free(start)) fail(sf.line, what + "start " + to_string(start) + " is on an obstacle");
    if (!s.map.is_free(goal)) fail(gf.line, what + "goal " + to_string(goal) + " is on an obstacle");
    if (start == goal) fail(gf.line, what + "goal " + to_string(goal) + " is the same cell as start");
    if (!s.map.reachable(start, goal)) {
      fail(gf.line, what + "goal " + to_string(goal) + " cannot be reached from start " + to_string(start) +
                        " over free cells");
    }
  };

  const auto fleet_f = top.get("vehicles", true);
  if (!fleet_f) {
    if (const auto ff = top.get("fleet", true)) fail(ff->line, "fleet is only allowed with vehicles: (a fleet scenario)");
    const Field sf = top.require("start");
    const Field gf = top.require("goal");
    s.start = read_cell_or_point(sf, grid, geo);
    s.goal = read_cell_or_point(gf, grid, geo);
    check_mark(grid_part.start_mark, 'S', sf, s.start);
    check_mark(grid_part.goal_mark, 'G', gf, s.goal);
    check_pair(sf, gf, s.start, s.goal, "");
  } else {
    // A fleet: `vehicles:` replaces start and goal (docs/scenarios.md#fleets).
    for (const char* key : {"start", "goal"}) {
      if (const auto f = top.get(key)) {
        fail(f->line, std::string(key) + " is not allowed with vehicles: (each vehicle gives its own start and goal)");
      }
    }
    for (const auto& mark : {grid_part.start_mark, grid_part.goal_mark}) {
      if (mark) fail(mark->second, "grid.map must not mark 'S' or 'G' in a fleet scenario (vehicles: gives the starts and goals)");
    }
    if (!fleet_f->node.IsSequence() || fleet_f->node.size() == 0 || fleet_f->node.size() > static_cast<std::size_t>(kMaxFleetVehicles)) {
      fail(fleet_f->line, "vehicles must be a list of 1.." + std::to_string(kMaxFleetVehicles) +
                         " vehicles ({id, start, goal, launch_s}), got " + describe(fleet_f->node));
    }
    read_list(*fleet_f, "vehicles", [&](const Field& item) {
      const MappingFields m(item, {"id", "start", "goal", "launch_s"});
      FleetVehicle v;
      v.line = item.line;
      const Field idf = m.require("id");
      v.id = read_int_in(idf, 1, std::numeric_limits<std::int32_t>::max());
      for (const FleetVehicle& o : s.vehicles) {
        if (o.id == v.id) {
          fail(idf.line, idf.path + " " + std::to_string(v.id) + " is already used by the vehicle on line " + std::to_string(o.line));
        }
      }
      const Field sf = m.require("start");
      const Field gf = m.require("goal");
      v.start = read_cell_or_point(sf, grid, geo);
      v.goal = read_cell_or_point(gf, grid, geo);
      check_pair(sf, gf, v.start, v.goal, "vehicle " + std::to_string(v.id) + ": ");
      for (const FleetVehicle& o : s.vehicles) {
        if (o.start == v.start) {
          fail(sf.line, sf.path + " " + to_string(v.start) + " is vehicle " + std::to_string(o.id) + "'s start too (line " +
                            std::to_string(o.line) + "); starts must be distinct cells");
        }
      }
      if (const auto lf = m.get("launch_s")) {
        v.launch_s = read_number(*lf, "a finite number >= 0 (seconds after the mission starts)", [](double x) { return x >= 0.0; });
      }
      s.vehicles.push_back(v);
    });
    s.start = s.vehicles.front().start;
    s.goal = s.vehicles.front().goal;
    if (const auto ff = top.get("fleet", true)) {
      const MappingFields m(*ff, {"separation_m"});
      if (const auto sep = m.get("separation_m")) {
        s.separation_m = read_number(*sep, "a finite number > 0 (metres)", [](double x) { return x > 0.0; });
      }
    }
  }

  if (const auto cf = top.get("cost", true)) s.weights = read_cost(*cf);

  NameRegistry names;
  if (const auto tf = top.get("threats", true)) {
    read_list(*tf, "threat zones", [&](const Field& item) {
      const MappingFields m(item, {"name", "center_m", "radius_m", "cost_per_km"});
      ThreatZone z;
      z.name = names.add(m.require("name"));
      z.center_m = read_center(m.require("center_m"), grid, geo);
      z.radius_m = read_radius(m);
      z.cost_per_km = read_distribution(m.require("cost_per_km"));
      s.threats.push_back(std::move(z));
    });
  }
  if (const auto pf = top.get("popups", true)) {
    read_list(*pf, "pop-up threats", [&](const Field& item) {
      const MappingFields m(item, {"name", "center_m", "radius_m", "appear_s"});
      Popup p;
      p.name = names.add(m.require("name"));
      p.center_m = read_center(m.require("center_m"), grid, geo);
      p.radius_m = read_radius(m);
      p.appear_s = read_number(m.require("appear_s"), "a finite number >= 0 (seconds after take-off)",
                               [](double v) { return v >= 0.0; });
      s.popups.push_back(std::move(p));
    });
  }
  // Only the shape is checked here: the executive owns uav:'s names and ranges, the simulators
  // true_vehicle:'s (true_vehicle_limits()).
  const auto overrides = [&](const char* section, std::vector<UavOverride>& into) {
    const auto uf = top.get(section, true);
    if (!uf) return;
    const std::string sec = section;
    if (!uf->node.IsMap()) fail(uf->line, sec + " must be a mapping of parameter name to number, got " + describe(uf->node));
    for (const auto& kv : uf->node) {
      const int key_line = node_line(kv.first, uf->line);
      if (!kv.first.IsScalar() || kv.first.Scalar().empty()) fail(key_line, sec + " keys must be parameter names, got " + describe(kv.first));
      const std::string key = kv.first.Scalar();
      for (const auto& o : into) {
        if (o.key == key) fail(key_line, "duplicate key '" + key + "' in " + sec + " (first given on line " + std::to_string(o.line) + ")");
      }
      const Field vf{kv.second, node_line(kv.second, key_line), sec + "." + key};
      into.push_back({key, read_number(vf, "a finite number", [](double) { return true; }), key_line});
    }
  };
  overrides("uav", s.uav);
  overrides("true_vehicle", s.true_vehicle);
  return s;
}

// --- writing ---

std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), ptr) : std::string("0");
}

std::string name_text(const std::string& name) {
  const bool plain = is_scenario_name(name) && name.front() != '-' && name.front() != '.' && name != "null" &&
                     name != "Null" && name != "NULL";
  if (plain) return name;
  std::string out = "\"";
  for (char ch : name) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string point_text(Vec2 p) { return "[" + number_text(p.x) + ", " + number_text(p.y) + "]"; }

// A fence point: {lat_deg, lon_deg} with 10 decimals (0.01 mm) when there is an origin.
std::string fence_point_text(Vec2 p, const std::optional<GeoFrame>& frame) {
  if (!frame) return point_text(p);
  const GeoPoint g = frame->to_geo(p);
  char buf[96];
  std::snprintf(buf, sizeof buf, "{lat_deg: %.10f, lon_deg: %.10f}", g.lat_deg, g.lon_deg);
  return buf;
}

std::string ring_text(const std::vector<Vec2>& ring, const std::optional<GeoFrame>& frame) {
  std::string out = "[";
  for (std::size_t i = 0; i < ring.size(); ++i) {
    out += (i ? ",\n      " : "") + fence_point_text(i + 1 == ring.size() ? ring.front() : ring[i], frame);
  }
  return out + "]";
}

// Counts YAML documents (and where the second starts) without building nodes.
class DocumentCounter final : public YAML::EventHandler {
 public:
  int documents = 0;
  int second_line = 1;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second_line = mark.line + 1;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

Result<Scenario> parse_scenario(std::string_view yaml, std::string_view source_name) {
  const std::string source(source_name);
  const auto error_at = [&](int line, std::string what) { return Error{source + ":" + std::to_string(line), std::move(what)}; };
  try {
    // Count documents with a parser that stops at the second: yaml-cpp 0.7's LoadAll never
    // returns on some malformed inputs (", " makes it build documents until memory runs out).
    const std::string text(yaml);
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
    }
    if (counter.documents > 1) {
      return error_at(counter.second_line, "a scenario file holds one YAML document; a second one starts here");
    }
    const YAML::Node doc = YAML::Load(text);
    if (counter.documents == 0 || doc.IsNull()) {
      return error_at(1, "the file is empty; expected a scenario (name:, grid:, start:, goal:, ...)");
    }
    return read_scenario(doc, yaml, source_name);
  } catch (const ParseFailure& e) {
    return error_at(e.line, e.what);
  } catch (const YAML::ParserException& e) {
    return error_at(e.mark.line + 1, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    return error_at(e.mark.line >= 0 ? e.mark.line + 1 : 1, "YAML error: " + e.msg);
  }
}

Result<Scenario> load_scenario(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string(), "cannot open the scenario file"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{file.string(), "cannot read the scenario file"};
  return parse_scenario(text.str(), file.string());
}

std::string to_yaml(const Scenario& s) {
  const Grid& grid = s.map.grid();
  std::string out;
  out += "name: " + name_text(s.name) + "\n";
  out += "grid:\n";
  out += "  layout: " + std::string(to_string(grid.layout())) + "\n";
  out += "  rows: " + std::to_string(grid.rows()) + "\n";
  out += "  cols: " + std::to_string(grid.cols()) + "\n";
  out += "  spacing_m: " + number_text(grid.spacing_m()) + "\n";
  out += "  map: |\n";
  // (the picture below includes the cells the fences block)
  for (int row = grid.rows() - 1; row >= 0; --row) {
    out += "    ";
    for (int col = 0; col < grid.cols(); ++col) {
      const Cell c{row, col};
      const bool marks = !s.is_fleet();
      out += marks && c == s.start ? 'S' : marks && c == s.goal ? 'G' : s.map.is_free(c) ? '.' : '#';
    }
    out += '\n';
  }
  std::optional<GeoFrame> frame;
  if (s.origin) {
    frame.emplace(*s.origin);
    const GeoOrigin& o = *s.origin;
    out += "origin: {lat_deg: " + number_text(o.point.lat_deg) + ", lon_deg: " + number_text(o.point.lon_deg) +
           ", alt_m: " + number_text(o.point.alt_m) + ", at_m: " + point_text(o.at_m) +
           ", flight_alt_m: " + number_text(o.flight_alt_m) + "}\n";
  }
  const auto fences_of = [&s](bool inclusion, Fence::Shape shape) {
    std::vector<const Fence*> found;
    for (const Fence& f : s.fences) {
      if (f.inclusion == inclusion && f.shape == shape) found.push_back(&f);
    }
    return found;
  };
  for (const Fence* f : fences_of(true, Fence::Shape::polygon)) out += "flight_area: " + ring_text(f->ring_m, frame) + "\n";
  if (const auto polys = fences_of(false, Fence::Shape::polygon); !polys.empty()) {
    out += "obstacle_polygons:\n";
    for (const Fence* f : polys) out += "  - " + ring_text(f->ring_m, frame) + "\n";
  }
  if (const auto circles = fences_of(false, Fence::Shape::circle); !circles.empty()) {
    out += "obstacle_circles:\n";
    for (const Fence* f : circles) {
      out += "  - {center: " + fence_point_text(f->center_m, frame) + ", radius_m: " + number_text(f->radius_m) + "}\n";
    }
  }
  if (!s.is_fleet()) {
    out += "start: " + to_string(s.start) + "\n";
    out += "goal: " + to_string(s.goal) + "\n";
  } else {
    out += "vehicles:\n";
    for (const FleetVehicle& v : s.vehicles) {
      out += "  - {id: " + std::to_string(v.id) + ", start: " + to_string(v.start) + ", goal: " + to_string(v.goal);
      if (v.launch_s != 0.0) out += ", launch_s: " + number_text(v.launch_s);
      out += "}\n";
    }
    out += "fleet:\n";
    out += "  separation_m: " + number_text(s.separation_m) + "\n";
  }
  out += "cost:\n";
  out += "  k1: " + number_text(s.weights.k1) + "\n";
  out += "  k2: " + number_text(s.weights.k2) + "\n";
  if (!s.threats.empty()) {
    out += "threats:\n";
    for (const ThreatZone& z : s.threats) {
      out += "  - name: " + name_text(z.name) + "\n";
      out += "    center_m: " + point_text(z.center_m) + "\n";
      out += "    radius_m: " + number_text(z.radius_m) + "\n";
      out += "    cost_per_km: {dist: " + std::string(to_string(z.cost_per_km.kind())) + ", params: [";
      const auto params = z.cost_per_km.params();
      for (std::size_t i = 0; i < params.size(); ++i) out += (i ? ", " : "") + number_text(params[i]);
      out += "]}\n";
    }
  }
  if (!s.popups.empty()) {
    out += "popups:\n";
    for (const Popup& p : s.popups) {
      out += "  - name: " + name_text(p.name) + "\n";
      out += "    center_m: " + point_text(p.center_m) + "\n";
      out += "    radius_m: " + number_text(p.radius_m) + "\n";
      out += "    appear_s: " + number_text(p.appear_s) + "\n";
    }
  }
  if (!s.uav.empty()) {
    out += "uav:\n";
    for (const UavOverride& o : s.uav) out += "  " + name_text(o.key) + ": " + number_text(o.value) + "\n";
  }
  if (!s.true_vehicle.empty()) {
    out += "true_vehicle:\n";
    for (const UavOverride& o : s.true_vehicle) out += "  " + name_text(o.key) + ": " + number_text(o.value) + "\n";
  }
  return out;
}

}  // namespace hexnav
