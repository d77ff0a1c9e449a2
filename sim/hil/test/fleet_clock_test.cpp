// The lockstep clock (clock.hpp) flying a fleet over a scripted flight, no DDS: a dead executive
// (one that stops answering) ends in its vehicle's fail-safe hold while the other flies on, and
// the clock waits for it no more. The flight loop (sim/flight loop.hpp) is the real one, over
// fleet-corridor-2's two vehicles.
#include <catch2/catch.hpp>

#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/hil/clock.hpp"
#include "library.hpp"

using namespace hexnav;
using namespace hexnav::hil;
using executive::Mode;

namespace {

struct Flown {
  double t;
  Command c;
};

}  // namespace

namespace {

// Two vehicles (fleet-corridor-2's): vehicle index 0's executive answers only the ticks in
// `answers0`, index 1's every tick.
class TwoScripted final : public ClockedFlight {
 public:
  std::function<bool(long)> answers0 = [](long) { return true; };
  std::vector<std::vector<Flown>> flown{2};
  std::vector<std::vector<bool>> failsafe{2};
  std::vector<long> published;

  void take() override {
    for (std::size_t i = 0; i < 2; ++i) {
      if (awaited_[i] >= 0 && !cmd_[i] && (i == 1 || answers0(awaited_[i]))) {
        Command c;
        c.seq = static_cast<std::uint64_t>(awaited_[i]) + 1;
        c.tick = static_cast<std::uint64_t>(awaited_[i]);
        c.mode = Mode::following;
        cmd_[i] = c;
      }
    }
  }
  void wait_data(std::chrono::nanoseconds max) override { std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(max, std::chrono::milliseconds(1))); }
  void publish_tick(long k, double) override { published.push_back(k); }
  void resend_tick() override {}
  void expect_tick(std::size_t i, long k) override {
    awaited_[i] = k;
    cmd_[i].reset();
  }
  const std::optional<Command>& tick_command(std::size_t i) const override { return cmd_[i]; }
  const std::optional<Command>& newest_command(std::size_t i) const override { return cmd_[i]; }
  bool answered(std::size_t, std::uint32_t) const override { return false; }
  bool request_seen(std::size_t, std::uint32_t) const override { return false; }
  void record_replan(std::size_t, std::uint32_t, double) override {}
  void flying(std::size_t i, double t, const Command& c, bool fs) override {
    flown[i].push_back({t, c});
    failsafe[i].push_back(fs);
  }

 private:
  long awaited_[2] = {-1, -1};
  std::optional<Command> cmd_[2];
};

struct FleetLoop {
  explicit FleetLoop(long steps) : scenario(hexnav::test::load("fleet-corridor-2")) {
    config = *executive::ExecutiveConfig::from_overrides(scenario.uav, scenario.source);
    for (std::size_t i = 0; i < 2; ++i) {
      auto& v = loop.add(std::make_unique<flight::LoopVehicle>(scenario, i, config, 0.0, 10.0, models[i]));
      v.rec.set_plan({v.scenario.start, v.scenario.goal}, 0.0);
      v.launch_s = 0.0;  // both in the sky from tick 0
    }
    loop.launch((static_cast<double>(steps) - 0.5) * 0.1);
  }
  Scenario scenario;
  executive::ExecutiveConfig config;
  VehicleModel models[2] = {VehicleModel{VehicleLimits{}}, VehicleModel{VehicleLimits{}}};
  flight::FlightLoop loop{150.0};
};

}  // namespace

TEST_CASE("lockstep clock, a fleet: a dead executive's vehicle holds (its fail-safe), is waited for no more, the other flies on",
          "[hil][clock][fleet]") {
  ClockOptions o;
  o.plan_timeout_s = 5.0;
  o.step_timeout_s = 5.0;  // never reached: the other vehicle's answer bounds the wait
  o.lost_after_s = 0.02;
  std::vector<std::string> lines;
  const Log log = [&](const std::string& l) { lines.push_back(l); };
  SECTION("dead from tick 3") {
    TwoScripted f;
    f.answers0 = [](long k) { return k < 3; };
    FleetLoop l(10);
    const ClockRun run = run_lockstep(l.loop, f, o, log, nullptr);
    CHECK(f.published.size() == 10);
    REQUIRE(f.flown[0].size() == 10);
    REQUIRE(f.flown[1].size() == 10);
    for (std::size_t k = 0; k < 10; ++k) {
      INFO("tick " << k);
      CHECK(f.failsafe[0][k] == (k >= 3));  // held by its fail-safe from the first tick it missed
      CHECK_FALSE(f.failsafe[1][k]);
      CHECK(f.flown[1][k].c.tick == k);  // the other flies its own commands
    }
    CHECK(run.step_timeouts == 1);  // lost once, then not waited for
    CHECK(run.failsafe_events == 1);
    CHECK(run.failsafe_ticks == 7);
    CHECK(run.early_end.empty());  // the time limit ended it
    REQUIRE(lines.size() == 1);
    CHECK_THAT(lines[0], Catch::StartsWith("the executive of vehicle 1 is not answering"));
    // The fail-safe's hold is recorded as holding.
    l.loop.close();
    const auto& samples = l.loop.vehicles()[0]->rec.record().samples;
    REQUIRE(samples.size() == 11);
    CHECK(samples.back().mode == Mode::holding);
  }
  SECTION("back at tick 6: its commands fly again") {
    TwoScripted f;
    f.answers0 = [](long k) { return k < 3 || k >= 6; };
    FleetLoop l(10);
    const ClockRun run = run_lockstep(l.loop, f, o, log, nullptr);
    REQUIRE(f.flown[0].size() == 10);
    for (std::size_t k = 0; k < 10; ++k) CHECK(f.failsafe[0][k] == (k >= 3 && k < 6));
    CHECK(f.flown[0][6].c.tick == 6);
    CHECK(run.failsafe_events == 1);
    CHECK(run.failsafe_ticks == 3);
  }
  SECTION("once the other has left the sky, three silent ticks end the mission") {
    TwoScripted f;
    f.answers0 = [](long k) { return k < 3; };
    FleetLoop l(10);
    l.loop.vehicles()[1]->max_ticks = 5;  // vehicle 2's time is up after 5 periods
    const ClockRun run = run_lockstep(l.loop, f, o, log, nullptr);
    CHECK(f.flown[1].size() == 5);
    CHECK(f.flown[0].size() == 7);  // ticks 0..6: 5, 6, 7 had no answer at all, the third ends it
    CHECK(run.early_end == "the executive of vehicle 1 is not responding");
  }
}
