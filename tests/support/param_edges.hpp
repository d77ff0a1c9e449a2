#pragma once

// Both edges of every command-line option of a parameter table (common/param_table.hpp): the
// value on each finite end and the nearest one beyond it, given to the program's own parser. An
// end the range includes must be taken, one beyond refused with a message naming the flag and
// the range; validate() must agree on what the flag took (and on a real value refused).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "hexnav/common/param_table.hpp"

namespace hexnav::test {

// What parsing a command line came to: taken, or the error printed.
struct ParseOutcome {
  bool ok = false;
  std::string error;
};

inline std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// parse(flag, value text): the outcome of the program's command line with that one option.
template <typename C>
void check_cli_edges(const params::Table<C>& table, const std::function<ParseOutcome(const std::string&, const std::string&)>& parse) {
  int flagged = 0;
  for (const params::Param<C>& p : table.params()) {
    if (p.flag.empty()) continue;
    ++flagged;
    const params::Range r = p.cli_range();
    const bool whole = p.kind != params::Kind::real;
    // Each finite end (taken unless open) and the nearest values on both sides of it; what is
    // taken beyond an end is what the range says (the off value may lie there).
    std::vector<double> values;
    const auto step = [&](double v) { return whole ? 1.0 : std::max(1.0, std::abs(v)) * 1e-6; };
    for (const double end : {r.min, r.max}) {
      if (!std::isfinite(end)) continue;
      const bool open = end == r.min ? r.min_open : r.max_open;
      if (!(r.off && *r.off == end)) CHECK(r.contains(end, p.kind) == !open);
      values.insert(values.end(), {end, end - step(end), end + step(end)});
    }
    if (p.range.off) values.push_back(*p.range.off);
    values.push_back(std::nan(""));
    for (const double v : values) {
      const bool taken = r.contains(v, p.kind);
      const std::string text = std::isnan(v) ? "nan" : number_text(v);
      INFO(table.name() << ": " << p.flag << " " << text);
      const ParseOutcome out = parse(p.flag, text);
      CHECK(out.ok == taken);
      if (!taken) {
        CHECK_THAT(out.error, Catch::Contains(p.flag));
        CHECK_THAT(out.error, Catch::Contains(r.bounds_text(p.kind)));
      }
      // validate() takes the table's range (with off); an integer beyond its type is not tried.
      if (taken || p.kind == params::Kind::real) {
        C c{};
        p.set(c, v);
        CHECK(table.validate(c).ok() == p.range.contains(v, p.kind));
      }
    }
  }
  CHECK(flagged > 0);
}

}  // namespace hexnav::test
