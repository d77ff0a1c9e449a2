// The executive service's options (service_params(), docs/executive.md#cli): one table gives the
// flags' ranges and ServiceOptions::validate(), so both ends of every range are taken or refused
// alike; hexnav-executive refuses a bad value naming the option and the range (exit 2, before
// any DDS) and shows the ranges in --help.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_cli.hpp"
#include "hexnav/executive/adapter/service.hpp"
#include "hexnav/executive/executive.hpp"
#include "param_edges.hpp"
#include "process.hpp"

using hexnav::executive::adapter::service_params;
using hexnav::executive::adapter::ServiceOptions;

namespace {

// The options as hexnav-executive adds them (main.cpp: the table's, the seq window by hand).
hexnav::test::ParseOutcome parse(const std::vector<std::string>& args, ServiceOptions& o) {
  CLI::App app{"test"};
  hexnav::params::add_cli_options(app, service_params(), o);
  hexnav::params::add_cli_option(app, service_params(), "command_seq_window", o.command_seq_window);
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

std::pair<int, std::string> run_executive(const std::vector<std::string>& args, const hexnav::test::TempDir& dir) {
  static int runs = 0;
  const auto log = dir / ("executive-" + std::to_string(++runs) + ".log");
  hexnav::test::Process p(HEXNAV_EXECUTIVE_PATH, args, log, {{"HEXNAV_PLAIN", "1"}});
  const auto st = p.wait_exit(std::chrono::seconds(20));
  REQUIRE(st.has_value());
  return {*st, p.log()};
}

}  // namespace

TEST_CASE("service options: the defaults validate and are the constants both ends share", "[executive][service][options]") {
  const ServiceOptions o;
  CHECK(o.validate().ok());
  CHECK(o.command_deadline_s == hexnav::dds::profile::kCommandDeadlineSimS);
  CHECK(o.command_deadline_s == 0.3);
  CHECK(o.speed == 1.0);
  CHECK(o.status_hz == 2.0);
  CHECK(o.threat_limits.per_source == 16);
  // Every number the service checks is in the table (the threat limits too).
  for (const char* name : {"domain", "vehicle_id", "speed", "command_deadline_s", "rt_priority", "status_hz", "exit_after_s",
                           "command_seq_window", "threat_limits.per_source", "threat_limits.max_radius_m",
                           "threat_limits.max_center_m", "sync_timeout_s", "window_ticks", "path_cells_capacity"}) {
    INFO(name);
    CHECK(service_params().find(name) != nullptr);
  }
  CHECK(service_params().params().size() == 14);
}

TEST_CASE("service options: both edges of every flag's range, the flag and validate() agreeing", "[executive][service][options]") {
  hexnav::test::check_cli_edges<ServiceOptions>(service_params(), [](const std::string& flag, const std::string& value) {
    ServiceOptions o;
    auto out = parse({flag + "=" + value}, o);
    if (out.ok) CHECK(o.validate().ok());
    return out;
  });
}

TEST_CASE("service options: the ranges the CLI and validate() disagreed on are the CLI's", "[executive][service][options]") {
  // speed: [1e-3, 1000] (validate() took (0, 1000]); status_hz [0.1, 100] ((0, 100]);
  // max_radius_m [1, 1e6] ((0, 1e6]); max_center_m [1, 1e9] (any finite > 0).
  ServiceOptions o;
  o.speed = 1e-4;
  CHECK(error_text(o.validate()) == std::string("speed: must be a finite number in [0.001, 1000], got 0.0001"));
  o = {};
  o.status_hz = 0.05;
  CHECK(error_text(o.validate()) == std::string("status_hz: must be a finite number in [0.1, 100] Hz, got 0.05"));
  o = {};
  o.threat_limits.max_radius_m = 0.5;
  CHECK(error_text(o.validate()) == std::string("threat_limits.max_radius_m: must be a finite number in [1, 1000000] m, got 0.5"));
  o = {};
  o.threat_limits.max_center_m = 2e9;
  CHECK(error_text(o.validate()) == std::string("threat_limits.max_center_m: must be a finite number in [1, 1000000000] m, got 2000000000"));
  o = {};
  o.sync_timeout_s = 0.0;
  CHECK(error_text(o.validate()) == std::string("sync_timeout_s: must be a finite number in (0, 60] s, got 0"));
  o = {};
  o.command_seq_window = 0;
  CHECK(error_text(o.validate()) == std::string("command_seq_window: must be a whole number >= 1 us, got 0"));
}

TEST_CASE("service options: --command-seq-window takes every uint64 from 1 up, exactly", "[executive][service][options]") {
  ServiceOptions o;
  REQUIRE(parse({"--command-seq-window", "18446744073709551615"}, o).ok);
  CHECK(o.command_seq_window == std::numeric_limits<std::uint64_t>::max());
  REQUIRE(parse({"--command-seq-window", "9007199254740993"}, o).ok);
  CHECK(o.command_seq_window == 9007199254740993ULL);  // beyond 2^53: not through a double
  const auto bad = parse({"--command-seq-window", "0"}, o);
  CHECK_FALSE(bad.ok);
  CHECK_THAT(bad.error, Catch::Contains("--command-seq-window: must be a whole number >= 1 us, got 0"));
}

TEST_CASE("hexnav-executive: a value outside its range exits 2 naming the option and the range, --help shows them",
          "[executive][service][options][cli]") {
  hexnav::test::TempDir dir;
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--speed", "0.0009"}, "--speed: must be a finite number in [0.001, 1000], got 0.0009"},
           {{"--speed", "1000.5"}, "--speed: must be a finite number in [0.001, 1000], got 1000.5"},
           {{"--status-hz", "0.09"}, "--status-hz: must be a finite number in [0.1, 100] Hz, got 0.09"},
           {{"--command-deadline", "0.009"}, "--command-deadline: must be a finite number in [0.01, 3600] s, got 0.009"},
           {{"--rt-priority", "100"}, "--rt-priority: must be a whole number 0 (do not ask) or in 1..99, got 100"},
           {{"--domain", "231"}, "--domain: must be a whole number in 0..230, got 231"},
           {{"--threat-per-source", "65"}, "--threat-per-source: must be a whole number in 1..64, got 65"},
           {{"--threat-max-center", "nan"}, "--threat-max-center: must be a finite number in [1, 1000000000] m, got nan"}}) {
    const auto [status, log] = run_executive(args, dir);
    INFO(log);
    CHECK(status == 2);
    CHECK_THAT(log, Catch::Contains(message));
  }
  const auto [status, help] = run_executive({"--help"}, dir);
  CHECK(status == 0);
  CHECK_THAT(help, Catch::Contains("--speed FLOAT:[0.001, 1000]=1"));
  CHECK_THAT(help, Catch::Contains("--command-deadline FLOAT:[0.01, 3600] s=0.3"));
  CHECK_THAT(help, Catch::Contains("--rt-priority INT:0 (do not ask) or 1..99=50"));
  CHECK_THAT(help, Catch::Contains("--command-seq-window UINT:>= 1 us=604800000000"));
}
