#pragma once

// One parameter table per component (PX4's module.yaml idea): each parameter's name, unit,
// valid range, source and meaning, with how to read and write it in the component's config
// struct. The one table drives the component's validate(), the scenario's `uav:` overrides
// (errors at FILE:LINE), CLI ranges (param_cli.hpp) and the docs tables (markdown(); a test
// compares docs/*.md with it). The default is what the config struct's initialiser says (read
// through get(C{})), so there is no second copy of it to disagree.
//
// Not for the real-time loop: tables allocate (std::function, std::string). Components validate
// once at start-up.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"

namespace hexnav::params {

enum class Kind : std::uint8_t { real, integer, flag };

// A number as the tables show it: whole numbers below 1e10 in full ("4294967295"), others %g
// with up to 6 significant digits ("0.35", "1e-07" -> "1e-7", "6.048e11"); a whole number %g
// would round is in full too ("9007199254740992", not "9.0072e15").
inline std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  const bool g_rounds = std::strtod(buf, nullptr) != v;
  if (v == std::floor(v) && (std::abs(v) < 1e10 || (g_rounds && std::abs(v) < 1e18))) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string s(buf);
  // "1e+06" reads worse than "1e6" in a table.
  for (const char* from : {"e+0", "e+", "e-0"}) {
    const auto at = s.find(from);
    if (at == std::string::npos) continue;
    s.replace(at, std::char_traits<char>::length(from), from[1] == '-' ? "e-" : "e");
    break;
  }
  return s;
}

// The values a parameter may take: [min, max], each end open or closed, always finite; `off`
// is one more value outside it that is allowed (e.g. 0 meaning "off" or "automatic").
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::optional<double> off;
  std::string off_text;  // what `off` means ("off", "free cells / 6")

  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false, {}, {}}; }
  static Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false, {}, {}}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false, {}, {}}; }
  static Range left_open(double lo, double hi) { return {lo, hi, true, false, {}, {}}; }
  static Range right_open(double lo, double hi) { return {lo, hi, false, true, {}, {}}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true, {}, {}}; }
  Range or_off(double value, std::string text) const {
    Range r = *this;
    r.off = value;
    r.off_text = std::move(text);
    return r;
  }

  bool contains(double v, Kind kind) const {
    if (off && v == *off) return true;
    if (!std::isfinite(v)) return false;
    if (kind != Kind::real && v != std::floor(v)) return false;
    if (kind == Kind::flag) return v == 0.0 || v == 1.0;
    if (min_open ? !(v > min) : !(v >= min)) return false;
    if (max_open ? !(v < max) : !(v <= max)) return false;
    return true;
  }

  // "> 0", "(0, 10]", "1..1000" (whole numbers), "0 (off) or [1, 1e6)".
  std::string text(Kind kind) const {
    if (kind == Kind::flag) return "0 or 1";
    return off_prefix() + bounds_text(kind);
  }
  // "0 (off) or " when there is an off value.
  std::string off_prefix() const { return off ? format_number(*off) + (off_text.empty() ? "" : " (" + off_text + ")") + " or " : ""; }
  // The range without the off value.
  std::string bounds_text(Kind kind) const {
    std::string s;
    const bool lo = std::isfinite(min);
    const bool hi = std::isfinite(max);
    if (kind == Kind::integer && lo && hi && !min_open && !max_open) {
      s = format_number(min) + ".." + format_number(max);
    } else if (lo && hi) {
      s = std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) + (max_open ? ")" : "]");
    } else if (lo) {
      s = std::string(min_open ? "> " : ">= ") + format_number(min);
    } else if (hi) {
      s = std::string(max_open ? "< " : "<= ") + format_number(max);
    } else {
      s = "any";
    }
    return s;
  }
};

// One parameter of config struct C. get/set work in the table's unit (degrees where the unit
// says so); the struct may hold another (radians).
template <typename C>
struct Param {
  std::string name;  // the key: in `uav:`, in messages ("name: ..."), in the docs
  std::string unit;  // as the user writes it ("m/s", "deg/s"); "" for none
  Kind kind = Kind::real;
  Range range;
  std::string source;       // where the value comes from ("paper 6.3", "ours")
  std::string description;  // what it does
  std::function<double(const C&)> get;
  std::function<void(C&, double)> set;
  bool overridable = true;  // settable from a scenario's `uav:` (listed apart in the docs otherwise)
  std::string flag;         // the command-line flag that sets it ("--status-period"), if any
  // The command line takes range.off too (the planner's --domain 4294967295); false when off
  // is only the default's meaning ("0: automatic") and the flag must name a value in range.
  bool cli_takes_off = true;
  // The program adds the flag itself, with cli_check(): its value does not go through a double
  // (a uint64 beyond 2^53), so add_cli_options() skips it; the docs still list it.
  bool cli_by_hand = false;

  // What the command line accepts: the range, without off unless cli_takes_off.
  Range cli_range() const {
    if (cli_takes_off || !range.off) return range;
    Range r = range;
    r.off.reset();
    r.off_text.clear();
    return r;
  }

  // "must be a finite number in (0, 10] s", "must be a whole number >= 1" (without the name
  // or the value).
  std::string rule() const {
    if (kind == Kind::flag) return "must be 0 or 1";
    const std::string u = unit.empty() ? "" : " " + unit;
    const std::string r = range.bounds_text(kind);
    const bool interval = !r.empty() && r[0] != '>' && r[0] != '<' && r != "any";
    return std::string(kind == Kind::integer ? "must be a whole number " : "must be a finite number ") + range.off_prefix() +
           (interval ? "in " : "") + r + u;
  }
};

// Accessors for a plain member. A converted one holds to_struct(the table's value) and shows
// from_struct(what it holds): deg_to_rad / rad_to_deg for a key in degrees over radians (the very
// functions, so a value set from a table is bit for bit what the code computed before).
using Conversion = double (*)(double);
inline double identity(double v) { return v; }

template <typename C, typename T>
std::function<double(const C&)> getter(T C::*member, Conversion from_struct = identity) {
  return [member, from_struct](const C& c) { return from_struct(static_cast<double>(c.*member)); };
}
template <typename C, typename T>
std::function<void(C&, double)> setter(T C::*member, Conversion to_struct = identity) {
  return [member, to_struct](C& c, double v) {
    if constexpr (std::is_same_v<T, bool>) {
      c.*member = v != 0.0;
    } else if constexpr (std::is_integral_v<T>) {
      c.*member = static_cast<T>(std::llround(v));
    } else {
      c.*member = static_cast<T>(to_struct(v));
    }
  };
}

// A cross-field rule: ok when it holds, else an Error whose `where` is the key of the parameter
// whose override gets the blame (for the line number) and `what` what is wrong.
template <typename C>
using Rule = std::function<Result<void>(const C&)>;

template <typename C>
class Table {
 public:
  // name: what the table is called in docs markers and `hexnav params` ("executive").
  explicit Table(std::string name) : name_(std::move(name)) {}

  const std::string& name() const { return name_; }
  const std::vector<Param<C>>& params() const { return params_; }

  // A member parameter (kind from the member's type unless given).
  template <typename T>
  Table& add(std::string name, std::string unit, T C::*member, Range range, std::string source, std::string description,
             Conversion to_struct = identity, Conversion from_struct = identity) {
    Param<C> p;
    p.name = std::move(name);
    p.unit = std::move(unit);
    p.kind = std::is_same_v<T, bool> ? Kind::flag : std::is_integral_v<T> ? Kind::integer : Kind::real;
    p.range = std::move(range);
    p.source = std::move(source);
    p.description = std::move(description);
    p.get = getter(member, from_struct);
    p.set = setter(member, to_struct);
    params_.push_back(std::move(p));
    return *this;
  }
  Table& add(Param<C> p) {
    params_.push_back(std::move(p));
    return *this;
  }
  // Marks the last parameter added: not settable from `uav:`.
  Table& internal() {
    params_.back().overridable = false;
    return *this;
  }
  // Gives the last parameter added its command-line flag.
  Table& flag(std::string f) {
    params_.back().flag = std::move(f);
    return *this;
  }
  // The last parameter's flag does not take its off value (Param::cli_takes_off).
  Table& flag_without_off() {
    params_.back().cli_takes_off = false;
    return *this;
  }
  // The program adds the last parameter's flag itself (Param::cli_by_hand).
  Table& flag_by_hand() {
    params_.back().cli_by_hand = true;
    return *this;
  }
  Table& rule(Rule<C> r) {
    rules_.push_back(std::move(r));
    return *this;
  }

  // Every parameter and rule of `inner`, reached through `member` (the vehicle limits inside
  // the executive's config).
  template <typename Inner>
  Table& include(Inner C::*member, const Table<Inner>& inner) {
    for (const Param<Inner>& ip : inner.params()) {
      Param<C> p;
      p.name = ip.name;
      p.unit = ip.unit;
      p.kind = ip.kind;
      p.range = ip.range;
      p.source = ip.source;
      p.description = ip.description;
      p.overridable = ip.overridable;
      p.flag = ip.flag;
      p.cli_takes_off = ip.cli_takes_off;
      p.cli_by_hand = ip.cli_by_hand;
      p.get = [member, g = ip.get](const C& c) { return g(c.*member); };
      p.set = [member, s = ip.set](C& c, double v) { s(c.*member, v); };
      params_.push_back(std::move(p));
    }
    for (const Rule<Inner>& r : inner.rules()) {
      rules_.push_back([member, r](const C& c) { return r(c.*member); });
    }
    return *this;
  }

  const std::vector<Rule<C>>& rules() const { return rules_; }

  const Param<C>* find(std::string_view name) const {
    for (const Param<C>& p : params_) {
      if (p.name == name) return &p;
    }
    return nullptr;
  }

  // Every parameter in its range (in table order), then every rule. Ok when usable, else an
  // Error at the key, "key: must be ..., got X" (out_of_range; a rule's own kind).
  Result<void> validate(const C& c) const {
    for (const Param<C>& p : params_) {
      const double v = p.get(c);
      if (!p.range.contains(v, p.kind)) return Error{p.name, p.rule() + ", got " + format_number(v), ErrorKind::out_of_range};
    }
    for (const Rule<C>& r : rules_) {
      if (Result<void> e = r(c); !e.ok()) return e;
    }
    return {};
  }

  // `base` with a scenario's overrides applied, then validated. An unknown or internal name, a
  // value out of range or a broken rule is an Error at "source:LINE" of the override to blame
  // (just the source when a rule no override touched fails); `prefix` names the mapping.
  Result<C> apply(const std::vector<UavOverride>& overrides, std::string_view source, C base = C{},
                  std::string_view prefix = "uav") const {
    const auto where = [&](int line) { return std::string(source) + (line > 0 ? ":" + std::to_string(line) : ""); };
    const std::string pre = std::string(prefix) + ".";
    for (const UavOverride& o : overrides) {
      const Param<C>* p = find(o.key);
      if (p == nullptr || !p->overridable) {
        return Error{where(o.line), "unknown " + std::string(prefix) + " parameter '" + o.key + "' (known: " + names() + ")",
                     ErrorKind::not_found};
      }
      if (!p->range.contains(o.value, p->kind)) {
        return Error{where(o.line), pre + p->name + ": " + p->rule() + ", got " + format_number(o.value), ErrorKind::out_of_range};
      }
      p->set(base, o.value);
    }
    if (Result<void> e = validate(base); !e.ok()) {
      int line = 0;
      for (const UavOverride& o : overrides) {
        if (o.key == e.error().where) line = o.line;
      }
      return Error{where(line), pre + e.error().to_string(), e.error().kind};
    }
    return base;
  }

  // `c` in the table's own names: "name value" (a flag "name on/off"), in table order, for each
  // parameter named in `always` and each other one whose value differs from `base`'s, but none
  // named in `skip`; joined by ", ". For summaries (the plan report's planner settings).
  std::string describe(const C& c, const C& base, std::initializer_list<std::string_view> always,
                       std::initializer_list<std::string_view> skip = {}) const {
    const auto in = [](std::initializer_list<std::string_view> names, const std::string& n) {
      for (const std::string_view x : names) {
        if (x == n) return true;
      }
      return false;
    };
    std::string s;
    for (const Param<C>& p : params_) {
      if (in(skip, p.name)) continue;
      const double v = p.get(c);
      if (!in(always, p.name) && v == p.get(base)) continue;
      s += (s.empty() ? "" : ", ") + p.name + " " + value_text(p, v);
    }
    return s;
  }

  // The overridable names, comma-separated.
  std::string names() const {
    std::string s;
    for (const Param<C>& p : params_) {
      if (p.overridable) s += (s.empty() ? "" : ", ") + p.name;
    }
    return s;
  }

  // The docs table: | key | unit | default | valid | source | meaning |, the overridable
  // parameters first; the others (if any) in a second table after "Not settable from `uav:`".
  std::string markdown(const C& defaults = C{}) const {
    std::string s;
    const auto table = [&](bool overridable) {
      std::string t = "| key | unit | default | valid | source | meaning |\n|---|---|---|---|---|---|\n";
      for (const Param<C>& p : params_) {
        if (p.overridable != overridable) continue;
        t += "| `" + p.name + "` | " + cell(p.unit) + " | " + value_text(p, p.get(defaults)) + " | " +
             cell(p.range.text(p.kind)) + " | " + cell(p.source) + " | " + cell(p.description) + " |\n";
      }
      return t;
    };
    s += table(true);
    bool any_internal = false;
    for (const Param<C>& p : params_) any_internal = any_internal || !p.overridable;
    if (any_internal) s += "\nNot settable from `uav:`:\n\n" + table(false);
    return s;
  }

  // The command-line table: | option | unit | default | valid | meaning |, flagged params only;
  // "valid" is what the flag takes, a default that is the off value shows its meaning.
  std::string markdown_cli(const C& defaults = C{}) const {
    std::string t = "| option | unit | default | valid | meaning |\n|---|---|---|---|---|\n";
    for (const Param<C>& p : params_) {
      if (p.flag.empty()) continue;
      t += "| `" + p.flag + "` | " + cell(p.unit) + " | " + cli_default_text(p, p.get(defaults)) + " | " +
           cell(p.cli_range().text(p.kind)) + " | " + cell(p.description) + " |\n";
    }
    return t;
  }

  // A flag's default as help and the docs show it: "0.3", "on", "0 (automatic)" for an off
  // value the flag itself does not take.
  static std::string cli_default_text(const Param<C>& p, double v) {
    std::string s = value_text(p, v);
    if (!p.cli_takes_off && p.range.off && v == *p.range.off && !p.range.off_text.empty()) s += " (" + p.range.off_text + ")";
    return s;
  }

 private:
  static std::string cell(const std::string& text) {
    std::string out;
    for (const char ch : text) {
      if (ch == '|') out += "\\|";
      else out += ch;
    }
    return out;
  }
  static std::string value_text(const Param<C>& p, double v) {
    if (p.kind == Kind::flag) return v != 0.0 ? "on" : "off";
    return format_number(v);
  }

  std::string name_;
  std::vector<Param<C>> params_;
  std::vector<Rule<C>> rules_;
};

// The generated block of a docs file: the text between "<!-- params:NAME begin -->" and
// "<!-- params:NAME end -->" lines (without them); nullopt when the markers are missing.
inline std::optional<std::string> docs_block(std::string_view doc, std::string_view name) {
  const std::string begin = "<!-- params:" + std::string(name) + " begin -->\n";
  const std::string end = "<!-- params:" + std::string(name) + " end -->";
  const auto b = doc.find(begin);
  if (b == std::string_view::npos) return std::nullopt;
  const auto from = b + begin.size();
  const auto e = doc.find(end, from);
  if (e == std::string_view::npos) return std::nullopt;
  return std::string(doc.substr(from, e - from));
}

// `doc` with the block NAME replaced by `text` (which ends in a newline); a not_found Error
// (where: the markers) when the markers are missing.
inline Result<std::string> replace_docs_block(std::string_view doc, std::string_view name, std::string_view text) {
  const std::string begin = "<!-- params:" + std::string(name) + " begin -->\n";
  const std::string end = "<!-- params:" + std::string(name) + " end -->";
  const auto missing = [&] { return Error{"<!-- params:" + std::string(name) + " begin/end -->", "no such markers", ErrorKind::not_found}; };
  const auto b = doc.find(begin);
  if (b == std::string_view::npos) return missing();
  const auto from = b + begin.size();
  const auto e = doc.find(end, from);
  if (e == std::string_view::npos) return missing();
  return std::string(doc.substr(0, from)) + std::string(text) + std::string(doc.substr(e));
}

}  // namespace hexnav::params
