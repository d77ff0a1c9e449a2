// The parameter tables of docs/ are generated (sim/cli/doc_tables.hpp): each docs file's block
// between <!-- params:NAME begin/end --> must be exactly what the component's table gives, so a
// parameter added, renamed or re-ranged in code without its docs fails here.
// `hexnav params --update-docs .` rewrites them.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "doc_tables.hpp"

namespace {

std::filesystem::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? std::filesystem::path(s) : std::filesystem::current_path();
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("every docs parameter table is the one its component's table generates", "[params][docs]") {
  for (const hexnav::cli::DocTable& t : hexnav::cli::doc_tables()) {
    INFO("table " << t.name << " in " << t.doc << " (regenerate: hexnav params --update-docs .)");
    const std::string doc = read(source_dir() / t.doc);
    const auto block = hexnav::params::docs_block(doc, t.name);
    REQUIRE(block.has_value());
    CHECK(*block == t.markdown());
  }
}

TEST_CASE("the generated tables list every parameter of the components' tables", "[params][docs]") {
  // A row per parameter, so a table that drops one fails (not just a stale doc).
  const std::string md = hexnav::executive::executive_params().markdown();
  for (const auto& p : hexnav::executive::executive_params().params()) {
    CHECK_THAT(md, Catch::Contains("| `" + p.name + "` |"));
  }
  CHECK(hexnav::executive::executive_params().params().size() == 33);
  CHECK(hexnav::planner::icaco_params().params().size() == 29);
  CHECK(hexnav::planner::caco_params().params().size() == 11);
  const std::string cli = hexnav::planner::adapter::planner_service_params().markdown_cli();
  CHECK_THAT(cli, Catch::Contains("| `--status-period` | s | 1 | [0.01, 3600] |"));
  CHECK_THAT(cli, Catch::Contains("| `--domain` |  | 0 | 4294967295 (Cyclone's default) or 0..230 |"));
}

TEST_CASE("the services' and the simulator's option tables list every flagged option once", "[params][docs][options]") {
  const auto rows = [](const std::string& md, const std::string& flag) {
    int n = 0;
    for (auto at = md.find("| `" + flag + "` |"); at != std::string::npos; at = md.find("| `" + flag + "` |", at + 1)) ++n;
    return n;
  };
  const auto& exec = hexnav::executive::adapter::service_params();
  const std::string exec_md = exec.markdown_cli();
  int flagged = 0;
  for (const auto& p : exec.params()) {
    if (p.flag.empty()) continue;
    ++flagged;
    CHECK(rows(exec_md, p.flag) == 1);
  }
  CHECK(flagged == 11);
  CHECK_THAT(exec_md, Catch::Contains("| `--speed` |  | 1 | [0.001, 1000] |"));
  CHECK_THAT(exec_md, Catch::Contains("| `--command-deadline` | s | 0.3 | [0.01, 3600] |"));
  CHECK_THAT(exec_md, Catch::Contains("| `--command-seq-window` | us | 6.048e11 | >= 1 |"));
  const auto& sim = hexnav::hil::sim_params();
  const std::string sim_md = sim.markdown_cli();
  for (const auto& p : sim.params()) CHECK(rows(sim_md, p.flag) == 1);
  CHECK(sim.params().size() == 12);
  // The command deadline both ends agree on, once.
  CHECK_THAT(sim_md, Catch::Contains("| `--command-deadline` | s | 0.3 | [0.01, 3600] |"));
  CHECK_THAT(sim_md, Catch::Contains("| `--max-time` | s | 0 (automatic, as hexnav fly) | [1, 10000000] |"));
  CHECK_THAT(sim_md, Catch::Contains("| `--mission-id` |  | 0 (from the time and the pid) | 1..9007199254740992 |"));
  // The planner's --exit-after and the bridge's numbers: from their tables too.
  const std::string planner_md = hexnav::planner::adapter::planner_service_params().markdown_cli();
  CHECK(rows(planner_md, "--exit-after") == 1);
  const auto& bridge = hexnav::bridge::bridge_params();
  const std::string bridge_md = bridge.markdown_cli();
  flagged = 0;
  for (const auto& p : bridge.params()) {
    if (p.flag.empty()) continue;
    ++flagged;
    CHECK(rows(bridge_md, p.flag) == 1);
  }
  CHECK(flagged == 5);
  CHECK_THAT(bridge_md, Catch::Contains("| `--queue` |  | 1024 | 16..1000000 |"));
  CHECK_THAT(bridge_md, Catch::Contains("| `--exit-after` | s | 0 | 0 (until SIGINT/SIGTERM) or (0, 1000000000] |"));
}
