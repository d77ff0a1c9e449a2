// Closed-loop flights over the scenario library and 200+ seeded random pop-up missions
// (issue "Local planning"): zero violations, and every flight that does not reach the goal
// ends holding safely with a stated reason.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>

#include "flight_checks.hpp"
#include "hexnav/flight/campaign.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/scengen/popups.hpp"
#include "library.hpp"

using namespace hexnav;
using namespace hexnav::flight;

namespace {

std::filesystem::path library() {
  const char* d = std::getenv("HEXNAV_SOURCE_DIR");
  return std::filesystem::path(d != nullptr ? d : ".") / "sim" / "scenarios";
}

using hexnav::test::load;

using hexnav::test::options_for;

struct Tally {
  int flights = 0;
  int reached = 0;
  int held = 0;
  int replans = 0;
};

void fly_missions(const std::string& map, int popups, int missions, std::uint64_t seed0, Tally& tally) {
  const Scenario base = load(map);
  const FlightOptions o = options_for(base);
  const Plan plan = icaco_planner()(base.map, base.cost_model(), base.start, base.goal, 1);
  REQUIRE_FALSE(plan.cells.empty());
  for (int m = 0; m < missions; ++m) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(m);
    Scenario s = base;
    scengen::PopupPlacement place;
    place.count = popups;
    place.cruise_speed_mps = o.exec.limits.v_max_mps;
    // Vary the threats more than the defaults: bigger, further off the path, earlier or later.
    place.radius_max_frac = 0.8;
    place.lateral_max_frac = 0.5;
    place.lead_max_s = 60.0;
    const auto pops = scengen::place_popups(s, plan.cells, place, seed);
    REQUIRE(pops.ok());
    s.popups = *pops;
    FlightOptions fo = o;
    fo.seed = seed;
    const Result<FlightResult> r = fly(s, fo, icaco_planner());
    INFO(map << ", " << popups << " pop-ups, seed " << seed);
    REQUIRE(r.ok());
    INFO("end: " << r->end_reason << ", replans " << r->replans << ", t " << r->total_time_s);
    CHECK(r->violations == 0);
    CHECK(r->vehicle_clamps == 0);
    // A pop-up born on top of the vehicle is an incursion, not a violation (docs/flight.md#pop-ups).
    for (const PopupEvent& e : r->popups) {
      if (e.appeared_s >= 0) CHECK_FALSE(e.deferred);
    }
    // Arrived at the goal, or holding safely for a stated terminal reason.
    hexnav::test::check_flight_end(*r, s, fo.exec);
    ++(r->reached ? tally.reached : tally.held);
    hexnav::test::check_flight_limits(*r, fo.exec.idwa.control_period_s);
    tally.replans += r->replans;
    ++tally.flights;
  }
}

}  // namespace

TEST_CASE("Every scenario of the library is flown to the goal with no violation", "[flight][library]") {
  for (const auto& entry : std::filesystem::directory_iterator(library())) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    if (name == "random-300") continue;  // flown by its own case (long)
    const Scenario s = load(name);
    if (s.is_fleet()) continue;  // flown as fleets: fleet_system_tests
    const FlightOptions o = options_for(s);
    const Result<FlightResult> r = fly(s, o, icaco_planner());
    INFO(name);
    REQUIRE(r.ok());
    INFO("end: " << r->end_reason);
    CHECK(r->reached);
    CHECK(r->violations == 0);
    CHECK(r->vehicle_clamps == 0);
    hexnav::test::check_flight_end(*r, s, o.exec);
    hexnav::test::check_flight_limits(*r, o.exec.idwa.control_period_s);
  }
}

TEST_CASE("The true vehicle apart from the believed one: equal limits fly the same, and turning 20 % slower or braking 40 % worse than IDWA assumes the flight stays safe and what it could not fly is counted", "[flight][truth]") {
  const Scenario base = load("terrain-20-popups");
  const FlightOptions o = options_for(base);
  const Result<FlightResult> believed = fly(base, o, icaco_planner());
  REQUIRE(believed.ok());
  CHECK(believed->vehicle_clamps == 0);  // the believed vehicle flies every command as given
  // A true_vehicle: that says what the executive believes: the same flight, sample for sample.
  Scenario same = base;
  same.true_vehicle = {{"omega_max_degps", 20.0, 1}, {"decel_mps2", 10.0, 2}};
  const Result<FlightResult> r0 = fly(same, o, icaco_planner());
  REQUIRE(r0.ok());
  REQUIRE(r0->samples.size() == believed->samples.size());
  for (std::size_t i = 0; i < r0->samples.size(); ++i) {
    CHECK(r0->samples[i].state.position_m == believed->samples[i].state.position_m);
    CHECK(r0->samples[i].state.heading_rad == believed->samples[i].state.heading_rad);
  }
  for (const auto& [key, value] : {std::pair{"omega_max_degps", 16.0}, std::pair{"decel_mps2", 6.0}}) {
    Scenario s = base;
    s.true_vehicle = {{key, value, 1}};
    const Result<FlightResult> r = fly(s, o, icaco_planner());
    INFO(key << " " << value);
    REQUIRE(r.ok());
    CHECK(r->reached);
    CHECK(r->violations == 0);
    CHECK(r->vehicle_clamps > 0);  // commands beyond the true vehicle, flown as far as it can: counted
    CHECK(r->samples.back().state.position_m != believed->samples.back().state.position_m);
    CHECK_THAT(summary_json(s, *r, 1), Catch::Matchers::Contains("\"true_vehicle\""));
  }
}

TEST_CASE("random-300 is flown to the goal with no violation", "[flight][library][long]") {
  const Scenario s = load("random-300");
  const FlightOptions o = options_for(s);
  const Result<FlightResult> r = fly(s, o, exact_planner());
  REQUIRE(r.ok());
  INFO("end: " << r->end_reason);
  CHECK(r->reached);
  CHECK(r->violations == 0);
  CHECK(r->vehicle_clamps == 0);
  hexnav::test::check_flight_end(*r, s, o.exec);
  hexnav::test::check_flight_limits(*r, o.exec.idwa.control_period_s);
}

// 8 x 25 = 200 seeded missions with 0..3 pop-ups on the 20x20 and 30x30 terrain maps, one
// test case per map and count so that CTest runs them in parallel.
#define HEXNAV_MISSIONS(map, k, seed0)                                                               \
  TEST_CASE("Random missions: " map " with " #k " pop-ups", "[flight][missions]") {               \
    Tally t;                                                                                      \
    fly_missions(map, k, 25, seed0, t);                                                           \
    CHECK(t.flights == 25);                                                                       \
    /* Most pop-ups are avoidable: the loop must get there, not merely hold safely. */            \
    CHECK(t.reached >= 22);                                                                       \
    WARN(map << ", " << k << " pop-ups: " << t.reached << " reached, " << t.held << " held, "     \
              << t.replans << " replans");                                                        \
  }
HEXNAV_MISSIONS("terrain-20", 0, 1000)
HEXNAV_MISSIONS("terrain-20", 1, 1100)
HEXNAV_MISSIONS("terrain-20", 2, 1200)
HEXNAV_MISSIONS("terrain-20", 3, 1300)
HEXNAV_MISSIONS("terrain-30", 0, 2000)
HEXNAV_MISSIONS("terrain-30", 1, 2100)
HEXNAV_MISSIONS("terrain-30", 2, 2200)
HEXNAV_MISSIONS("terrain-30", 3, 2300)

TEST_CASE("Random missions: u-trap-20 with 1..3 pop-ups", "[flight][missions]") {
  Tally t;
  for (int k = 1; k <= 3; ++k) fly_missions("u-trap-20", k, 8, 3000 + 100 * static_cast<std::uint64_t>(k), t);
  CHECK(t.flights == 24);
  // Each flight was checked in fly_missions (arrived or a stated terminal hold, no violation,
  // the vehicle's limits); most must arrive, as on the terrain maps (24 of 24 when this was written).
  CHECK(t.reached >= 22);
  WARN("u-trap-20: " << t.reached << " reached, " << t.held << " held, " << t.replans << " replans");
}

// The campaign of docs/experiments.md#pop-up-campaign, 50 missions of it (popup_campaign runs
// 1000): no violation, no hold with a flyable route (false dead end).
TEST_CASE("Pop-up campaign: 50 seeded missions, no violation, no false dead end", "[flight][campaign][long]") {
  std::vector<CampaignMap> maps;
  for (const char* name : {"terrain-20", "terrain-30"}) {
    auto m = prepare_campaign_map(load(name), exact_planner());
    REQUIRE(m.ok());
    maps.push_back(std::move(*m));
  }
  int reached = 0, held = 0, false_dead = 0, incursions = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const CampaignMap& m = maps[static_cast<std::size_t>((seed - 1) % 2)];
    const MissionOutcome o = run_campaign_mission(m, campaign_mission(m, CampaignParams{}, seed), seed, exact_planner());
    INFO(campaign_csv_line(o));
    CHECK(o.violations == 0);
    CHECK(o.end_reason.rfind("error", 0) != 0);
    reached += o.reached;
    held += o.held;
    false_dead += o.false_dead_end;
    incursions += o.incursions;
  }
  CHECK(reached + held == 50);
  // Issue 14 item 6: no hold with a flyable route on these seeds (main had two, seeds 3 and 37:
  // IDWA stood at a pop-up's band until the replans ran out; docs/experiments.md#pop-up-campaign).
  CHECK(false_dead == 0);
  WARN("campaign, 50 missions: " << reached << " reached, " << held << " held, " << false_dead << " false dead ends, "
                                 << incursions << " pop-ups entered after their time");
}
