#pragma once

// Command-line options from a parameter table (param_table.hpp): the flag's range check and its
// help text come from the table, so the CLI accepts exactly what validate() accepts.

#include <optional>
#include <stdexcept>
#include <string>

#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_table.hpp"

namespace hexnav::params {

namespace detail {
// The number `text` spells, whole ("12", "1e-6", "nan"); nullopt for anything else.
inline std::optional<double> cli_number(const std::string& text) {
  std::size_t used = 0;
  try {
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}
}  // namespace detail

// A CLI11 check that takes what the parameter's flag takes (Param::cli_range: its range, without
// off when the flag does not take it): "must be a finite number in (0, 10] s, got 12" otherwise.
template <typename C>
CLI::Validator cli_check(const Param<C>& param) {
  Param<C> p = param;
  p.range = param.cli_range();
  p.get = nullptr;
  p.set = nullptr;
  return CLI::Validator(
      [p](std::string& text) -> std::string {
        const auto v = detail::cli_number(text);
        if (!v) return "must be a number, got " + text;
        if (!p.range.contains(*v, p.kind)) return p.rule() + ", got " + text;
        return {};
      },
      p.range.text(p.kind) + (p.unit.empty() ? "" : " " + p.unit));
}

// The same check for an option that is no table's parameter: a finite number in `range`
// (CLI::Range lets NaN through: every comparison with it is false).
inline CLI::Validator cli_check(const Range& range, const std::string& unit = {}) {
  const std::string u = unit.empty() ? "" : " " + unit;
  return CLI::Validator(
      [range, u](std::string& text) -> std::string {
        const auto v = detail::cli_number(text);
        if (!v) return "must be a number, got " + text;
        if (!range.contains(*v, Kind::real)) return "must be a finite number " + range.text(Kind::real) + u + ", got " + text;
        return {};
      },
      range.text(Kind::real) + u);
}

// The table parameter `name` (which must exist: a typo is a bug, so it throws).
template <typename C>
const Param<C>& param_of(const Table<C>& table, std::string_view name) {
  const Param<C>* p = table.find(name);
  if (p == nullptr) throw std::logic_error("no parameter " + std::string(name) + " in table " + table.name());
  return *p;
}

// The check for table parameter `name`.
template <typename C>
CLI::Validator cli_check(const Table<C>& table, std::string_view name) {
  return cli_check(param_of(table, name));
}

// An option for every parameter of `table` that has a flag (but not one added by hand): it
// sets the parameter in `config` (which must outlive parsing), shows its default and meaning,
// and checks its range.
template <typename C>
void add_cli_options(CLI::App& app, const Table<C>& table, C& config) {
  for (const Param<C>& p : table.params()) {
    if (p.flag.empty() || p.cli_by_hand) continue;
    const auto set = p.set;
    app.add_option_function<double>(p.flag, [set, &config](double v) { set(config, v); }, p.description)
        ->type_name(p.kind == Kind::real ? "FLOAT" : "INT")
        ->check(cli_check(p))
        ->default_str(Table<C>::cli_default_text(p, p.get(config)));
  }
}

// The option of a parameter added by hand (Param::cli_by_hand), parsed by CLI11 as T itself:
// its flag, meaning, default and range check from the table.
template <typename C, typename T>
CLI::Option* add_cli_option(CLI::App& app, const Table<C>& table, std::string_view name, T& value) {
  const Param<C>& p = param_of(table, name);
  return app.add_option(p.flag, value, p.description)->check(cli_check(p))->capture_default_str();
}

}  // namespace hexnav::params
