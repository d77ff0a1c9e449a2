#pragma once

// Command-line options from a parameter table (param_table.hpp): the flag's range check and its
// help text come from the table, so the CLI accepts exactly what validate() accepts.

#include <string>

#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_table.hpp"

namespace hexnav::params {

// A CLI11 check that takes what the parameter's range takes ("must be a finite number, (0, 10]
// s, got 12" otherwise).
template <typename C>
CLI::Validator cli_check(const Param<C>& p) {
  return CLI::Validator(
      [p](std::string& text) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "must be a number, got " + text;
        }
        if (used != text.size()) return "must be a number, got " + text;
        if (!p.range.contains(v, p.kind)) return p.rule() + ", got " + text;
        return {};
      },
      p.range.text(p.kind) + (p.unit.empty() ? "" : " " + p.unit));
}

// The check for table parameter `name` (which must exist: a typo is a bug, so it throws).
template <typename C>
CLI::Validator cli_check(const Table<C>& table, std::string_view name) {
  const Param<C>* p = table.find(name);
  if (p == nullptr) throw std::logic_error("no parameter " + std::string(name) + " in table " + table.name());
  return cli_check(*p);
}

// An option for every parameter of `table` that has a flag: it sets the parameter in `config`
// (which must outlive parsing), shows its default and meaning, and checks its range.
template <typename C>
void add_cli_options(CLI::App& app, const Table<C>& table, C& config) {
  for (const Param<C>& p : table.params()) {
    if (p.flag.empty()) continue;
    const auto set = p.set;
    app.add_option_function<double>(p.flag, [set, &config](double v) { set(config, v); }, p.description)
        ->check(cli_check(p))
        ->default_str(format_number(p.get(config)));
  }
}

}  // namespace hexnav::params
