// hexnav-mission-planner's options (planner_service_params(), docs/mission-planner.md): one table
// gives the flags' ranges (as main() adds them: add_cli_options) and
// PlannerServiceOptions::validate(), so both ends of every range, --exit-after's too, are taken
// or refused alike.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_cli.hpp"
#include "hexnav/mission_planner/adapter/planner_service.hpp"
#include "param_edges.hpp"

using hexnav::planner::adapter::planner_service_params;
using hexnav::planner::adapter::PlannerServiceOptions;

namespace {

hexnav::test::ParseOutcome parse(const std::vector<std::string>& args, PlannerServiceOptions& o) {
  CLI::App app{"test"};
  hexnav::params::add_cli_options(app, planner_service_params(), o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::ostringstream out, err;
    app.exit(e, out, err);
    return {false, err.str()};
  }
  return {true, {}};
}

}  // namespace

TEST_CASE("planner service options: the defaults validate, --exit-after is in the table", "[planner_dds][options]") {
  const PlannerServiceOptions o;
  CHECK(o.validate().ok());
  CHECK(o.exit_after_s == 0.0);
  const auto* p = planner_service_params().find("exit_after_s");
  REQUIRE(p != nullptr);
  CHECK(p->flag == "--exit-after");
  CHECK(planner_service_params().params().size() == 7);
}

TEST_CASE("planner service options: both edges of every flag's range, the flag and validate() agreeing", "[planner_dds][options]") {
  hexnav::test::check_cli_edges<PlannerServiceOptions>(planner_service_params(), [](const std::string& flag, const std::string& value) {
    PlannerServiceOptions o;
    auto out = parse({flag + "=" + value}, o);
    if (out.ok) CHECK(o.validate().ok());
    return out;
  });
  PlannerServiceOptions o;
  REQUIRE(parse({"--exit-after", "1e9"}, o).ok);
  CHECK(o.exit_after_s == 1e9);
  CHECK_THAT(parse({"--exit-after", "-1"}, o).error, Catch::Contains("--exit-after: must be a finite number 0 (until SIGINT/SIGTERM) or in (0, 1000000000] s, got -1"));
}
