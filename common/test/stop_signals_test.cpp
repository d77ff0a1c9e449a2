#include <catch2/catch.hpp>

#include <chrono>

#include "hexnav/common/stop_signals.hpp"

TEST_CASE("StopSignals takes SIGINT and SIGTERM synchronously and times out without them", "[stop_signals]") {
  const hexnav::StopSignals stop;  // blocks them in this (the only) thread
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(stop.wait(0.05) == 0);
  CHECK(std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(45));
  REQUIRE(raise(SIGTERM) == 0);  // pending, not delivered: the process goes on
  CHECK(stop.wait(1.0) == SIGTERM);
  REQUIRE(raise(SIGINT) == 0);
  CHECK(stop.wait(-1.0) == SIGINT);
  CHECK(std::string(hexnav::StopSignals::name(SIGINT)) == "SIGINT");
  CHECK(std::string(hexnav::StopSignals::name(0)) == "no signal");
}
