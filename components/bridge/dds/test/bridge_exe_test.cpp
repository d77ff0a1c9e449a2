// hexnav-bridge as a process (docs/bridge.md#options): a bad command line exits 2 naming the flag
// and its range (bridge_params()); a set-up that fails -- an address that is none, a port already
// taken, a scenario file that is not there -- exits 1 with the Error naming it; --exit-after 0.
#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "process.hpp"

using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 166;

const std::map<std::string, std::string>& env() {
  static const std::map<std::string, std::string> e{{"CYCLONEDDS_URI", "file://" HEXNAV_SOURCE_DIR_FOR_TESTS "/deploy/cyclonedds-loopback.xml"},
                                                     {"HEXNAV_PLAIN", "1"}};
  return e;
}

std::pair<std::optional<int>, std::string> run(const std::vector<std::string>& args, const hexnav::test::TempDir& dir) {
  static int runs = 0;
  hexnav::test::Process p(HEXNAV_BRIDGE_PATH, args, dir / ("bridge-" + std::to_string(++runs) + ".log"), env());
  const auto st = p.wait_exit(20s);
  return {st, p.log()};
}

}  // namespace

TEST_CASE("hexnav-bridge: a bad command line exits 2 naming the flag and its range", "[bridge][cli][errors]") {
  hexnav::test::TempDir dir;
  const auto [st, log] = run({"--queue", "15"}, dir);
  CHECK(st == std::optional<int>(2));
  CHECK_THAT(log, Catch::Contains("--queue: must be a whole number in 16..1000000, got 15"));
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--port", "65536"}, {"--status-period", "-1"},
                                               {"--exit-after", "nan"}, {"--domain", "231"}}) {
    INFO(args[0]);
    CHECK(run(args, dir).first == std::optional<int>(2));
  }
}

TEST_CASE("hexnav-bridge: a set-up that fails exits 1 with the Error naming what failed", "[bridge][cli][errors]") {
  hexnav::test::TempDir dir;
  const std::string domain = std::to_string(kDomain);
  SECTION("--bind that is no address") {
    const auto [st, log] = run({"--domain", domain, "--port", "0", "--bind", "not-an-ip"}, dir);
    CHECK(st == std::optional<int>(1));
    CHECK_THAT(log, Catch::Contains("set-up failed: --bind not-an-ip: not an IP address"));
  }
  SECTION("a scenario file that is not there") {
    const std::string missing = (dir / "missing.yaml").string();
    const auto [st, log] = run({"--domain", domain, "--port", "0", "--scenario", missing}, dir);
    CHECK(st == std::optional<int>(1));
    CHECK_THAT(log, Catch::Contains("set-up failed: " + missing + ": cannot open the scenario file"));
  }
  SECTION("a port another bridge holds") {
    hexnav::test::Process first(HEXNAV_BRIDGE_PATH, {"--domain", domain, "--port", "0", "--exit-after", "60"}, dir / "first.log", env());
    REQUIRE(first.wait_for_log("page http://", 20s));
    std::smatch m;
    const std::string first_log = first.log();
    REQUIRE(std::regex_search(first_log, m, std::regex("ws://127\\.0\\.0\\.1:([0-9]+)")));
    const std::string port = m[1];
    const auto [st, log] = run({"--domain", domain, "--port", port}, dir);
    CHECK(st == std::optional<int>(1));
    CHECK_THAT(log, Catch::Contains("set-up failed: cannot listen on 127.0.0.1:" + port + ": "));
    first.signal(SIGTERM);
    CHECK(first.wait_exit(20s) == std::optional<int>(0));
  }
  SECTION("--exit-after: exits 0 by itself") {
    const auto [st, log] = run({"--domain", domain, "--port", "0", "--exit-after", "0.2"}, dir);
    CHECK(st == std::optional<int>(0));
    CHECK_THAT(log, Catch::Contains("--exit-after reached"));
  }
}
