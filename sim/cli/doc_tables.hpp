#pragma once

// The generated parameter tables of docs/: which table goes between which markers of which file
// (param_table.hpp's docs_block). `hexnav params` prints and rewrites them; tests/
// params_docs_test.cpp fails when a docs file's block differs from what the table gives.

#include <functional>
#include <string>
#include <vector>

#include "hexnav/bridge/options.hpp"
#include "hexnav/common/param_table.hpp"
#include "hexnav/executive/adapter/service.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/mission_planner/adapter/planner_service.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/icaco.hpp"

namespace hexnav::cli {

struct DocTable {
  std::string name;   // the marker's and `hexnav params NAME`'s name
  std::string doc;    // the file under docs/ that shows it
  std::string about;  // one line for `hexnav params`
  std::function<std::string()> markdown;
  std::function<std::string()> text;  // name = default, range, unit: for a terminal
};

namespace detail {

template <typename C>
std::string plain_text(const params::Table<C>& t) {
  std::string s;
  const C defaults{};
  for (const params::Param<C>& p : t.params()) {
    const double v = p.get(defaults);
    s += p.name + " = " + (p.kind == params::Kind::flag ? std::string(v != 0 ? "on" : "off") : params::format_number(v)) +
         (p.unit.empty() ? "" : " " + p.unit) + "  (" + p.range.text(p.kind) + ")" + (p.overridable ? "" : " [not in uav:]") +
         (p.flag.empty() ? "" : " [" + p.flag + "]") + "  " + p.description + "\n";
  }
  return s;
}

}  // namespace detail

inline const std::vector<DocTable>& doc_tables() {
  static const std::vector<DocTable> tables{
      {"executive", "docs/executive.md", "the executive's uav: parameters (vehicle limits, IDWA, modes)",
       [] { return executive::executive_params().markdown(); }, [] { return detail::plain_text(executive::executive_params()); }},
      {"icaco", "docs/mission-planner.md", "ICACO's parameters (IcacoConfig, the default preset)",
       [] { return planner::icaco_params().markdown(); }, [] { return detail::plain_text(planner::icaco_params()); }},
      {"caco", "docs/mission-planner.md", "CACO's parameters (CacoConfig, the paper's)",
       [] { return planner::caco_params().markdown(); }, [] { return detail::plain_text(planner::caco_params()); }},
      {"planner_service", "docs/mission-planner.md", "hexnav-mission-planner's options from its table",
       [] { return planner::adapter::planner_service_params().markdown_cli(); },
       [] { return detail::plain_text(planner::adapter::planner_service_params()); }},
      {"executive_service", "docs/executive.md", "hexnav-executive's options from its table (ServiceOptions)",
       [] { return executive::adapter::service_params().markdown_cli(); },
       [] { return detail::plain_text(executive::adapter::service_params()); }},
      {"sim", "docs/hil-sim.md", "hexnav-sim's options from its table (SimOptions)", [] { return hil::sim_params().markdown_cli(); },
       [] { return detail::plain_text(hil::sim_params()); }},
      {"bridge", "docs/bridge.md", "hexnav-bridge's options from its table (ProgramOptions)",
       [] { return bridge::bridge_params().markdown_cli(); }, [] { return detail::plain_text(bridge::bridge_params()); }},
  };
  return tables;
}

}  // namespace hexnav::cli
