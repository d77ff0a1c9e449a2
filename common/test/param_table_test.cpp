// The generic parameter table (common/param_table.hpp): ranges, validation order, overrides with
// their lines, nesting, the docs table and its markers.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "hexnav/common/param_table.hpp"
#include "hexnav/common/vehicle.hpp"

using namespace hexnav;
using hexnav::params::Kind;
using hexnav::params::Range;
using hexnav::params::Table;

namespace {

struct Inner {
  double speed_mps = 5.0;
};

struct Outer {
  Inner inner;
  int count = 3;
  bool enabled = true;
  double angle_rad = deg_to_rad(10.0);
  double factor = 0.0;  // 0: off, else [1, 10)
  int buffer = 8;
};

const Table<Inner>& inner_table() {
  static const Table<Inner> table = [] {
    Table<Inner> t("inner");
    t.add("speed_mps", "m/s", &Inner::speed_mps, Range::left_open(0, 100), "ours", "how fast");
    return t;
  }();
  return table;
}

const Table<Outer>& outer_table() {
  static const Table<Outer> table = [] {
    Table<Outer> t("outer");
    t.include(&Outer::inner, inner_table());
    t.add("count", "", &Outer::count, Range::closed(1, 10), "paper", "how many");
    t.add("enabled", "", &Outer::enabled, Range{}, "ours", "switch");
    t.add("angle_deg", "deg", &Outer::angle_rad, Range::above(0), "ours", "an angle", deg_to_rad, rad_to_deg);
    t.add("factor", "", &Outer::factor, Range::right_open(1, 10).or_off(0, "off"), "ours", "a | factor");
    t.add("buffer", "", &Outer::buffer, Range::closed(1, 64), "ours", "capacity").internal();
    t.rule([](const Outer& o) -> Result<void> {
      if (o.count > o.buffer) return Error{"count", "must not exceed buffer"};
      return {};
    });
    return t;
  }();
  return table;
}

}  // namespace

TEST_CASE("param ranges: open and closed ends, whole numbers, an off value, non-finite refused", "[params]") {
  CHECK(Range::above(0).contains(1e-300, Kind::real));
  CHECK_FALSE(Range::above(0).contains(0.0, Kind::real));
  CHECK(Range::at_least(0).contains(0.0, Kind::real));
  CHECK_FALSE(Range::at_least(0).contains(std::numeric_limits<double>::infinity(), Kind::real));
  CHECK_FALSE(Range::at_least(0).contains(std::nan(""), Kind::real));
  CHECK(Range::left_open(0, 10).contains(10.0, Kind::real));
  CHECK_FALSE(Range::left_open(0, 10).contains(10.0 + 1e-12, Kind::real));
  CHECK_FALSE(Range::right_open(1, 10).contains(10.0, Kind::real));
  CHECK(Range::right_open(1, 10).or_off(0, "off").contains(0.0, Kind::real));
  CHECK_FALSE(Range::right_open(1, 10).or_off(0, "off").contains(0.5, Kind::real));
  CHECK(Range::closed(1, 10).contains(10.0, Kind::integer));
  CHECK_FALSE(Range::closed(1, 10).contains(2.5, Kind::integer));
  CHECK(Range{}.contains(1.0, Kind::flag));
  CHECK_FALSE(Range{}.contains(2.0, Kind::flag));

  CHECK(Range::above(0).text(Kind::real) == "> 0");
  CHECK(Range::at_least(0).text(Kind::real) == ">= 0");
  CHECK(Range::left_open(0, 10).text(Kind::real) == "(0, 10]");
  CHECK(Range::closed(1, 1000).text(Kind::integer) == "1..1000");
  CHECK(Range::right_open(1, 1e6).or_off(0, "off").text(Kind::real) == "0 (off) or [1, 1000000)");
  CHECK(params::format_number(0.35) == "0.35");
  CHECK(params::format_number(16777216) == "16777216");
  CHECK(params::format_number(4294967295.0) == "4294967295");
  CHECK(params::format_number(2.5e12) == "2.5e12");
  CHECK(params::format_number(604800000000.0) == "6.048e11");
  // A whole number %g would round: in full.
  CHECK(params::format_number(9007199254740992.0) == "9007199254740992");
  CHECK(params::format_number(1e-7) == "1e-7");
}

TEST_CASE("a table validates ranges in order then rules, naming the key and the value", "[params]") {
  const Table<Outer>& t = outer_table();
  Outer o;
  CHECK(t.validate(o).ok());
  o.inner.speed_mps = 0.0;
  CHECK(t.validate(o).error().kind == ErrorKind::out_of_range);
  CHECK(t.validate(o).error().where == "speed_mps");
  CHECK(error_text(t.validate(o)) == "speed_mps: must be a finite number in (0, 100] m/s, got 0");
  o = {};
  o.count = 11;
  CHECK(error_text(t.validate(o)) == "count: must be a whole number in 1..10, got 11");
  o = {};
  o.angle_rad = -0.1;
  CHECK_THAT(error_text(t.validate(o)), Catch::StartsWith("angle_deg: must be a finite number > 0 deg, got -5.729"));
  o = {};
  o.count = 9;
  o.buffer = 4;
  CHECK(error_text(t.validate(o)) == "count: must not exceed buffer");
}

TEST_CASE("overrides: set in the table's unit, errors at FILE:LINE of the override to blame", "[params]") {
  const Table<Outer>& t = outer_table();
  const auto ok = t.apply({{"speed_mps", 7.0, 3}, {"angle_deg", 30.0, 4}, {"enabled", 0.0, 5}, {"factor", 2.0, 6}}, "s.yaml");
  REQUIRE(ok.ok());
  CHECK(ok->inner.speed_mps == 7.0);
  CHECK(ok->angle_rad == deg_to_rad(30.0));  // bit for bit the conversion the code uses
  CHECK_FALSE(ok->enabled);
  CHECK(ok->factor == 2.0);

  const auto unknown = t.apply({{"speed", 1.0, 7}}, "s.yaml");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().to_string() ==
        "s.yaml:7: unknown uav parameter 'speed' (known: speed_mps, count, enabled, angle_deg, factor)");
  // An internal parameter is not settable from a scenario.
  const auto internal = t.apply({{"buffer", 16.0, 2}}, "s.yaml");
  REQUIRE_FALSE(internal.ok());
  CHECK(internal.error().where == "s.yaml:2");

  const auto frac = t.apply({{"count", 2.5, 9}}, "s.yaml");
  REQUIRE_FALSE(frac.ok());
  CHECK(frac.error().to_string() == "s.yaml:9: uav.count: must be a whole number in 1..10, got 2.5");

  const auto off = t.apply({{"factor", 0.5, 4}}, "s.yaml");
  REQUIRE_FALSE(off.ok());
  CHECK(off.error().to_string() == "s.yaml:4: uav.factor: must be a finite number 0 (off) or in [1, 10), got 0.5");

  // A broken rule blames the override of the key it names; none: just the file.
  Outer small;
  small.buffer = 2;
  const auto rule = t.apply({{"speed_mps", 1.0, 2}, {"count", 5.0, 8}}, "s.yaml", small);
  REQUIRE_FALSE(rule.ok());
  CHECK(rule.error().to_string() == "s.yaml:8: uav.count: must not exceed buffer");
  small.count = 5;
  const auto untouched = t.apply({{"speed_mps", 1.0, 2}}, "s.yaml", small);
  REQUIRE_FALSE(untouched.ok());
  CHECK(untouched.error().where == "s.yaml");
}

TEST_CASE("the docs table shows every parameter with its default from the struct", "[params]") {
  const std::string md = outer_table().markdown();
  CHECK_THAT(md, Catch::StartsWith("| key | unit | default | valid | source | meaning |\n|---|---|---|---|---|---|\n"
                                   "| `speed_mps` | m/s | 5 | (0, 100] | ours | how fast |\n"));
  CHECK_THAT(md, Catch::Contains("| `count` |  | 3 | 1..10 | paper | how many |\n"));
  CHECK_THAT(md, Catch::Contains("| `enabled` |  | on | 0 or 1 | ours | switch |\n"));
  CHECK_THAT(md, Catch::Contains("| `angle_deg` | deg | 10 | > 0 | ours | an angle |\n"));
  CHECK_THAT(md, Catch::Contains("| a \\| factor |"));  // a '|' in a cell is escaped
  CHECK_THAT(md, Catch::Contains("\nNot settable from `uav:`:\n\n| key |"));
  CHECK_THAT(md, Catch::EndsWith("| `buffer` |  | 8 | 1..64 | ours | capacity |\n"));
}

TEST_CASE("describe names the parameters asked for and those off the base, in the table's names", "[params]") {
  Outer o;
  CHECK(outer_table().describe(o, Outer{}, {"count"}) == "count 3");
  o.enabled = false;
  o.factor = 2.5;
  o.inner.speed_mps = 7.0;
  CHECK(outer_table().describe(o, Outer{}, {"count"}) == "speed_mps 7, count 3, enabled off, factor 2.5");
  CHECK(outer_table().describe(o, Outer{}, {}, {"speed_mps"}) == "enabled off, factor 2.5");
}

TEST_CASE("a flag without the off value, and the default that is it", "[params][options]") {
  Table<Outer> t("cli");
  t.add("factor", "", &Outer::factor, Range::right_open(1, 10).or_off(0, "automatic"), "ours", "a factor").flag("--factor");
  const auto& with_off = t.params().back();
  CHECK(with_off.cli_range().contains(0, Kind::real));
  t.flag_without_off();
  const auto& p = t.params().back();
  CHECK_FALSE(p.cli_range().contains(0, Kind::real));
  CHECK(p.cli_range().contains(1, Kind::real));
  CHECK(p.range.contains(0, Kind::real));  // validate() still takes the default
  CHECK_THAT(t.markdown_cli(), Catch::Contains("| `--factor` |  | 0 (automatic) | [1, 10) | a factor |"));
}

TEST_CASE("docs blocks between markers are found and replaced", "[params]") {
  const std::string doc = "intro\n<!-- params:outer begin -->\nold\n<!-- params:outer end -->\nrest\n";
  CHECK(params::docs_block(doc, "outer") == std::optional<std::string>("old\n"));
  CHECK_FALSE(params::docs_block(doc, "inner"));
  const Result<std::string> replaced = params::replace_docs_block(doc, "outer", "new\n");
  REQUIRE(replaced.ok());
  CHECK(*replaced == "intro\n<!-- params:outer begin -->\nnew\n<!-- params:outer end -->\nrest\n");
  const Result<std::string> missing = params::replace_docs_block(doc, "inner", "new\n");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind == ErrorKind::not_found);
  CHECK(missing.error().to_string() == "<!-- params:inner begin/end -->: no such markers");
}

TEST_CASE("the vehicle limits' table is VehicleLimits::validate", "[params][vehicle]") {
  const auto& t = vehicle_limits_params();
  CHECK(t.names() == "v_min_mps, v_max_mps, omega_max_degps, accel_mps2, decel_mps2, alpha_max_degps2");
  const auto* omega = t.find("omega_max_degps");
  REQUIRE(omega != nullptr);
  REQUIRE(omega->get);
  CHECK(omega->get(VehicleLimits{}) == Approx(20.0));
  VehicleLimits l;
  l.v_min_mps = 60.0;
  CHECK(error_text(l.validate()) == "v_min_mps: must not exceed v_max_mps");
}
