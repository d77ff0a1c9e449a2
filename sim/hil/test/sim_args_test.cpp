// hexnav-sim's command line: parse_args in-process, and the executable's exit statuses and
// messages for bad input (nothing is sent over DDS and nothing is written).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>

#include "hexnav/hil/options.hpp"
#include "hexnav/hil/simulator.hpp"
#include "param_edges.hpp"
#include "process.hpp"

using namespace hexnav::hil;
namespace fs = std::filesystem;

namespace {

fs::path source_dir() {
  const char* d = std::getenv("HEXNAV_SOURCE_DIR");
  return d != nullptr ? fs::path(d) : fs::current_path();
}
fs::path sim_exe() { return fs::path(HEXNAV_BIN_DIR) / "hexnav-sim"; }
std::string scenario(const std::string& name) { return (source_dir() / "sim" / "scenarios" / (name + ".yaml")).string(); }

// Runs hexnav-sim with args; its exit status and what it printed.
std::pair<int, std::string> run_sim(const std::vector<std::string>& args, const hexnav::test::TempDir& dir) {
  static int runs = 0;
  const fs::path log = dir / ("sim-" + std::to_string(++runs) + ".log");
  // Plain, asked for (the simulator refuses to run without credentials otherwise: docs/security.md#fail-closed).
  hexnav::test::Process p(sim_exe(), args, log,
                          {{"CYCLONEDDS_URI", "file://" + (source_dir() / "deploy" / "cyclonedds-loopback.xml").string()}, {"HEXNAV_PLAIN", "1"}});
  const auto st = p.wait_exit(std::chrono::seconds(30));
  REQUIRE(st.has_value());
  return {*st, p.log()};
}

}  // namespace

TEST_CASE("parse_args: defaults and every option", "[hil][args]") {
  const ParsedArgs d = parse_args({"s.yaml"});
  REQUIRE(d.options);
  CHECK(d.options->scenario == "s.yaml");
  CHECK(d.options->seed == 1);
  CHECK(d.options->out == "out/mission");
  CHECK(d.options->mode == ClockMode::lockstep);
  CHECK(d.options->domain == 0);
  CHECK(d.options->vehicle_id == 1);
  CHECK(d.options->mission_id == 0);
  CHECK(d.options->algo == Algorithm::icaco);
  CHECK(d.options->step_timeout_s == 5.0);
  CHECK(d.options->plan_timeout_s == 120.0);
  CHECK(d.options->start_timeout_s == 60.0);
  CHECK(d.options->max_time_s == 0.0);
  CHECK_FALSE(d.options->progress);
  CHECK_FALSE(d.options->withhold_from_s);
  CHECK(d.options->replan_deadline_ms == 0.0);  // the planner's default

  const ParsedArgs a = parse_args({"s.yaml", "--seed", "7", "--out", "/tmp/x", "--realtime", "--speed", "20", "--domain", "45",
                                   "--vehicle-id", "3", "--mission-id", "99", "--algo", "exact", "--step-timeout", "0.5",
                                   "--plan-timeout", "9", "--start-timeout", "2", "--max-time", "30", "--withhold-state",
                                   "10:12.5", "--quiet", "--progress", "--log-level", "debug", "--log-sink", "journal",
                                   "--replan-deadline-ms", "12.5"});
  REQUIRE(a.options);
  const SimOptions& o = *a.options;
  CHECK(o.seed == 7);
  CHECK(o.out == "/tmp/x");
  CHECK(o.mode == ClockMode::realtime);
  CHECK(o.speed == 20.0);
  CHECK(o.domain == 45);
  CHECK(o.vehicle_id == 3);
  CHECK(o.mission_id == 99);
  CHECK(o.algo == Algorithm::exact);
  CHECK(o.step_timeout_s == 0.5);
  CHECK(o.plan_timeout_s == 9.0);
  CHECK(o.start_timeout_s == 2.0);
  CHECK(o.max_time_s == 30.0);
  CHECK(*o.withhold_from_s == 10.0);
  CHECK(*o.withhold_to_s == 12.5);
  CHECK(o.withholds(10.0));
  CHECK(o.withholds(12.4));
  CHECK_FALSE(o.withholds(12.5));
  CHECK_FALSE(o.withholds(9.9));
  CHECK(o.replan_deadline_ms == 12.5);
  CHECK(parse_args({"s.yaml", "--replan-deadline-ms", "-1"}).options->replan_deadline_ms == -1.0);  // none
  CHECK(o.quiet);
  CHECK(o.progress);
  CHECK(o.log.level == spdlog::level::debug);
  CHECK(o.log.sink == hexnav::log::Sink::journal);

  const ParsedArgs h = parse_args({"--help"});
  CHECK_FALSE(h.options);
  CHECK(h.exit_code == 0);
  CHECK_THAT(h.out, Catch::Contains("--withhold-state"));
}

TEST_CASE("parse_args: bad command lines exit 2 with a message", "[hil][args]") {
  const auto error_of = [](std::vector<std::string> args) {
    const ParsedArgs r = parse_args(args);
    CHECK_FALSE(r.options);
    CHECK(r.exit_code == 2);
    return r.err;
  };
  CHECK_THAT(error_of({}), Catch::Contains("SCENARIO is required"));
  CHECK_THAT(error_of({"s.yaml", "--bogus"}), Catch::Contains("--bogus"));
  CHECK_THAT(error_of({"s.yaml", "--speed", "2"}), Catch::Contains("--speed: needs --realtime"));
  CHECK_THAT(error_of({"s.yaml", "--lockstep", "--realtime"}), Catch::Contains("excludes"));
  CHECK_THAT(error_of({"s.yaml", "--realtime", "--speed", "0"}), Catch::Contains("--speed"));
  CHECK_THAT(error_of({"s.yaml", "--withhold-state", "5"}), Catch::Contains("must be FROM:TO"));
  CHECK_THAT(error_of({"s.yaml", "--withhold-state", "7:5"}), Catch::Contains("must be FROM:TO"));
  CHECK_THAT(error_of({"s.yaml", "--withhold-state", "a:b"}), Catch::Contains("must be FROM:TO"));
  CHECK_THAT(error_of({"s.yaml", "--mission-id", "0"}), Catch::Contains("--mission-id"));
  CHECK_THAT(error_of({"s.yaml", "--algo", "astar"}), Catch::Contains("--algo"));
  CHECK_THAT(error_of({"s.yaml", "--domain", "300"}), Catch::Contains("--domain"));
  CHECK_THAT(error_of({"s.yaml", "--log-level", "loud"}), Catch::Contains("--log-level"));
  CHECK_THAT(error_of({"s.yaml", "--log-sink", "syslog"}), Catch::Contains("--log-sink"));
  CHECK_THAT(error_of({"s.yaml", "--step-timeout", "-1"}), Catch::Contains("--step-timeout"));
  CHECK_THAT(error_of({"s.yaml", "--max-time", "0.5"}), Catch::Contains("--max-time"));
  CHECK_THAT(error_of({"s.yaml", "--replan-deadline-ms", "nan"}), Catch::Contains("--replan-deadline-ms"));
  CHECK_THAT(error_of({"s.yaml", "--replan-deadline-ms", "-2"}), Catch::Contains("--replan-deadline-ms"));
  CHECK_THAT(error_of({"s.yaml", "--replan-deadline-ms", "4e6"}), Catch::Contains("--replan-deadline-ms"));
}

TEST_CASE("sim options: both edges of every flag's range, the flag and validate() agreeing", "[hil][args][options]") {
  CHECK(SimOptions{}.validate().ok());
  CHECK(SimOptions{}.command_deadline_s == hexnav::dds::profile::kCommandDeadlineSimS);
  hexnav::test::check_cli_edges<SimOptions>(sim_params(), [](const std::string& flag, const std::string& value) {
    const ParsedArgs r = parse_args({"s.yaml", "--realtime", flag + "=" + value});
    if (r.options) CHECK(r.options->validate().ok());
    return hexnav::test::ParseOutcome{r.options.has_value(), r.err};
  });
  // 0 is the default's meaning ("derived", "automatic"), not a value the flags take.
  CHECK_THAT(parse_args({"s.yaml", "--max-time", "0"}).err, Catch::Contains("--max-time: must be a finite number in [1, 10000000] s, got 0"));
  CHECK_THAT(parse_args({"s.yaml", "--mission-id", "0"}).err,
             Catch::Contains("--mission-id: must be a whole number in 1..9007199254740992, got 0"));
}

TEST_CASE("sim options: run_simulator refuses options outside the table before loading anything", "[hil][args][options]") {
  // A scenario that loads: without the check it would go on to fly (and wait for a planner).
  SimOptions o;
  o.scenario = scenario("u-trap-20");
  o.start_timeout_s = 0.001;
  o.step_timeout_s = 0.0;
  CHECK(run_simulator(o) == 2);
  o.step_timeout_s = 5.0;
  o.command_deadline_s = 4000.0;
  CHECK(run_simulator(o) == 2);
}

TEST_CASE("hexnav-sim: bad input exits 2 before anything is sent or written", "[hil][args]") {
  hexnav::test::TempDir dir;
  const std::string out = (dir / "out").string();
  {
    const auto [st, log] = run_sim({scenario("u-trap-20"), "--speed", "3", "--out", out}, dir);
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("--speed: needs --realtime"));
  }
  {
    const auto [st, log] = run_sim({(dir / "missing.yaml").string(), "--out", out, "--domain", "47"}, dir);
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("missing.yaml: cannot open the scenario file"));
  }
  {
    // A scenario error is FILE:LINE: what, as hexnav fly prints it.
    const fs::path bad = dir / "bad.yaml";
    std::ofstream(bad) << "name: bad\ngrid:\n  rows: 1\n  cols: 5\nstart: [0, 0]\ngoal: [0, 4]\n";
    const auto [st, log] = run_sim({bad.string(), "--out", out, "--domain", "47"}, dir);
    CHECK(st == 2);
    CHECK_THAT(log, Catch::StartsWith(bad.string() + ":3: "));
  }
  {
    const fs::path bad = dir / "uav.yaml";
    std::ifstream in(scenario("u-trap-20"));
    std::ofstream o(bad);
    o << in.rdbuf() << "uav: {warp_factor: 9}\n";
    o.close();
    const auto [st, log] = run_sim({bad.string(), "--out", out, "--domain", "47"}, dir);
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("unknown uav parameter 'warp_factor'"));
  }
  {
    std::ofstream(dir / "file") << "x";
    const auto [st, log] = run_sim({scenario("u-trap-20"), "--out", (dir / "file").string(), "--domain", "47"}, dir);
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("exists and is not a directory"));
  }
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("hexnav-sim: no planner answering is exit 1 after --start-timeout, with what it waited for", "[hil][args]") {
  hexnav::test::TempDir dir;
  const auto [st, log] = run_sim({scenario("u-trap-20"), "--out", (dir / "out").string(), "--domain", "48", "--start-timeout", "0.5"}, dir);
  CHECK(st == 1);
  CHECK_THAT(log, Catch::Contains("no plan for mission"));
  CHECK_THAT(log, Catch::Contains("hexnav-mission-planner"));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("hexnav mission: a bad scenario or a missing service exits 2 before anything starts", "[hil][args][mission]") {
  hexnav::test::TempDir dir;
  const fs::path hexnav_exe = sim_exe().parent_path() / "hexnav";
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "name: bad\ngrid:\n  rows: 1\n  cols: 5\nstart: [0, 0]\ngoal: [0, 4]\n";
  const auto run = [&](const std::vector<std::string>& args, const std::map<std::string, std::string>& env) {
    static int runs = 0;
    hexnav::test::Process p(hexnav_exe, args, dir / ("mission-" + std::to_string(++runs) + ".log"), env);
    const auto st = p.wait_exit(std::chrono::seconds(30));
    REQUIRE(st.has_value());
    return std::make_pair(*st, p.log());
  };
  const fs::path out = dir / "out";
  {
    const auto [st, log] = run({"mission", bad.string(), "--out", out.string(), "--domain", "49"}, {});
    CHECK(st == 2);
    CHECK_THAT(log, Catch::StartsWith(bad.string() + ":3: "));
  }
  {
    // No services beside it: HEXNAV_BIN_DIR names an empty directory.
    const fs::path empty = dir / "bin";
    fs::create_directories(empty);
    const auto [st, log] = run({"mission", scenario("u-trap-20"), "--out", out.string(), "--domain", "49"}, {{"HEXNAV_BIN_DIR", empty.string()}});
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("cannot find " + (empty / "hexnav-mission-planner").string()));
  }
  {
    const auto [st, log] = run({"mission", scenario("u-trap-20"), "--speed", "5"}, {});
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("--speed requires --realtime"));
  }
  {
    // Lockstep replans have no deadline (hexnav fly's trajectory, byte for byte).
    const auto [st, log] = run({"mission", scenario("u-trap-20"), "--replan-deadline-ms", "30"}, {});
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("--replan-deadline-ms requires --realtime"));
  }
  for (const char* budget : {"nan", "-2", "4e6"}) {
    const auto [st, log] = run({"mission", scenario("u-trap-20"), "--realtime", "--replan-deadline-ms", budget}, {});
    CHECK(st == 2);
    CHECK_THAT(log, Catch::Contains("--replan-deadline-ms"));
  }
  CHECK_FALSE(fs::exists(out));
}
