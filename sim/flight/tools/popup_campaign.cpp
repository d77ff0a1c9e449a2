// popup_campaign: the seeded random pop-up campaign of docs/experiments.md#pop-up-campaign.
//   popup_campaign --scenarios DIR [--missions N] [--seed S] [--csv FILE] [--planner icaco|exact]
//                  [--dump DIR]   (also writes each mission as DIR/campaign-<seed>.yaml, for hexnav fly)
//                  [--explain]    (prints the pop-ups and replans of every flight that held)
// Missions alternate terrain-20 (odd seeds) and terrain-30 (even seeds); mission i uses seed S + i. Prints a summary;
// --csv writes one line per mission. Exit status 1 when any flight had a violation.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "hexnav/flight/campaign.hpp"
#include "hexnav/common/scenario_file.hpp"

using namespace hexnav;
using namespace hexnav::flight;

int main(int argc, char** argv) {
  std::string dir = "sim/scenarios";
  std::string csv;
  std::string dump;
  std::string planner_name = "icaco";
  bool explain = false;
  long missions = 1000;
  std::uint64_t seed0 = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "popup_campaign: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--scenarios") dir = value();
      else if (a == "--csv") csv = value();
      else if (a == "--dump") dump = value();
      else if (a == "--planner") planner_name = value();
      else if (a == "--explain") explain = true;
      else if (a == "--missions") missions = std::stol(value());
      else if (a == "--seed") seed0 = std::stoull(value());
      else {
        std::cerr << "popup_campaign: unknown argument " << a << "\n";
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "popup_campaign: " << a << " needs a number\n";
      return 2;
    }
  }
  if (planner_name != "icaco" && planner_name != "exact") {
    std::cerr << "popup_campaign: --planner must be icaco or exact\n";
    return 2;
  }
  const Planner planner = planner_name == "icaco" ? icaco_planner() : exact_planner();
  std::vector<CampaignMap> maps;
  for (const char* name : {"terrain-20", "terrain-30"}) {
    const auto s = load_scenario(dir + "/" + name + ".yaml");
    if (!s.ok()) {
      std::cerr << "popup_campaign: " << s.error().to_string() << "\n";
      return 2;
    }
    auto m = prepare_campaign_map(*s, planner);
    if (!m.ok()) {
      std::cerr << "popup_campaign: " << m.error().to_string() << "\n";
      return 2;
    }
    maps.push_back(std::move(*m));
  }
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << campaign_csv_header();
  }
  const CampaignParams params;
  long reached = 0, held = 0, false_dead = 0, false_strict = 0, violating = 0, violations = 0, incursions = 0, with_incursion = 0,
       deferred = 0, errors = 0;
  double depth = 0.0, inside_s = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < missions; ++i) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(i);
    // Odd seeds fly terrain-20, even ones terrain-30, whatever --seed is.
    const CampaignMap& m = maps[static_cast<std::size_t>((seed - 1) % 2)];
    const Scenario s = campaign_mission(m, params, seed);
    if (!dump.empty()) std::ofstream(dump + "/campaign-" + std::to_string(seed) + ".yaml") << to_yaml(s);
    FlightResult flight;
    const MissionOutcome o = run_campaign_mission(m, s, seed, planner, explain ? &flight : nullptr);
    if (explain && o.held) {
      std::printf("mission %llu (%s): %s%s\n%s", static_cast<unsigned long long>(seed), o.map.c_str(), o.end_reason.c_str(),
                  o.false_dead_end_strict ? ", a false dead end (terrain margin kept too)" : o.false_dead_end ? ", a false dead end (pop-up margin only)" : "", explain_flight(s, flight).c_str());
    }
    if (out.is_open()) out << campaign_csv_line(o) << std::flush;
    if (o.end_reason.rfind("error", 0) == 0) ++errors;
    reached += o.reached;
    held += o.held;
    false_dead += o.false_dead_end;
    false_strict += o.false_dead_end_strict;
    violating += o.violations > 0;
    violations += o.violations;
    incursions += o.incursions;
    with_incursion += o.incursions > 0;
    deferred += o.deferred;
    depth = std::max(depth, o.incursion_depth_m);
    inside_s += o.incursion_time_s;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("missions %ld (seeds %llu..%llu, planner %s), wall %.1f s (%.2f s/mission)\n", missions,
              static_cast<unsigned long long>(seed0), static_cast<unsigned long long>(seed0 + missions - 1),
              planner_name.c_str(), wall, wall / static_cast<double>(std::max(1L, missions)));
  std::printf("reached %ld (%.1f %%), held %ld, false dead ends %ld (%ld also keeping the safety radius from terrain), errors %ld\n",
              reached, 100.0 * static_cast<double>(reached) / static_cast<double>(std::max(1L, missions)), held, false_dead,
              false_strict, errors);
  std::printf("violations %ld periods in %ld flights\n", violations, violating);
  std::printf("inside a pop-up after its appear_s: %ld pop-ups in %ld flights, %.1f s in all, max depth %.0f m; "
              "deferred pop-ups %ld\n",
              incursions, with_incursion, inside_s, depth, deferred);
  return violating > 0 ? 1 : 0;
}
