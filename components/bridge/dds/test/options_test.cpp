// hexnav-bridge's options (bridge_params(), docs/bridge.md#options): one table gives the numeric
// flags' ranges and ProgramOptions::validate(), so both ends of every range are taken or refused
// alike, by the command line main() parses (add_cli_options) and by validate().
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "hexnav/bridge/options.hpp"
#include "hexnav/common/cli11.hpp"
#include "param_edges.hpp"

using hexnav::bridge::bridge_params;
using hexnav::bridge::ProgramOptions;

namespace {

hexnav::test::ParseOutcome parse(const std::vector<std::string>& args, ProgramOptions& o) {
  CLI::App app{"test"};
  hexnav::bridge::add_cli_options(app, o);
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

TEST_CASE("bridge options: the defaults validate and every number is in the table", "[bridge][options]") {
  const ProgramOptions o;
  CHECK(o.validate().ok());
  CHECK(o.server.port == 8765);
  CHECK(o.server.queue_frames == 1024);
  CHECK(o.status_period_s == 10.0);
  CHECK(o.exit_after_s == 0.0);
  for (const char* name : {"domain", "port", "queue_frames", "status_period_s", "exit_after_s", "trail_points", "trail_every"}) {
    INFO(name);
    CHECK(bridge_params().find(name) != nullptr);
  }
  CHECK(bridge_params().params().size() == 7);
}

TEST_CASE("bridge options: both edges of every flag's range, the flag and validate() agreeing", "[bridge][options]") {
  hexnav::test::check_cli_edges<ProgramOptions>(bridge_params(), [](const std::string& flag, const std::string& value) {
    ProgramOptions o;
    auto out = parse({flag + "=" + value}, o);
    if (out.ok) CHECK(o.validate().ok());
    return out;
  });
}

TEST_CASE("bridge options: the flags set the fields main() hands on, the strings by hand", "[bridge][options]") {
  ProgramOptions o;
  REQUIRE(parse({"--domain", "7", "--port", "0", "--queue", "16", "--status-period", "0", "--exit-after", "2.5", "--bind",
                 "0.0.0.0", "--record", "r.mcap", "--scenario", "s.yaml", "--security", "creds", "--plain"},
                o)
              .ok);
  CHECK(o.bridge.domain == 7);
  CHECK(o.server.port == 0);
  CHECK(o.server.queue_frames == 16);
  CHECK(o.status_period_s == 0.0);
  CHECK(o.exit_after_s == 2.5);
  CHECK(o.server.bind == "0.0.0.0");
  CHECK(o.bridge.record == "r.mcap");
  CHECK(o.bridge.scenario == "s.yaml");
  CHECK(o.security == "creds");
  CHECK(o.plain);
  // A value beyond a range names the flag and the range.
  ProgramOptions bad;
  CHECK_THAT(parse({"--queue", "15"}, bad).error, Catch::Contains("--queue: must be a whole number in 16..1000000, got 15"));
  CHECK_THAT(parse({"--port", "65536"}, bad).error, Catch::Contains("--port: must be a whole number in 0..65535, got 65536"));
  // The numbers off the command line are checked by validate(), at their key.
  ProgramOptions o2;
  o2.bridge.trail_every = 0;
  CHECK(error_text(o2.validate()) == std::string("trail_every: must be a whole number in 1..1000000, got 0"));
}
