#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/flight/fleet.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/flight/report.hpp"
#include "fly_record.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

struct FlyOptions {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string out;
  std::string planner = "icaco";
  double max_time_s = 0.0;
  double popup_guard_m = 0.0;
  std::string record;  // --record FILE.mcap (docs/recording.md)
};

Result<int> run_fly(const FlyOptions& o) {
  Result<Scenario> s = load_scenario(o.scenario);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
    return kExitBadInput;
  }
  const Scenario& sc = *s;
  if (!o.record.empty() && sc.is_fleet()) return Error{"--record", "a fleet scenario (vehicles:) is not recorded by hexnav fly yet"};
  const auto exec = executive::ExecutiveConfig::from_overrides(sc.uav, sc.source);
  if (!exec) {
    std::fprintf(stderr, "%s\n", exec.error().to_string().c_str());
    return kExitBadInput;
  }
  if (const auto truth = true_vehicle_limits(sc, exec->limits); !truth) {
    std::fprintf(stderr, "%s\n", truth.error().to_string().c_str());
    return kExitBadInput;
  }
  const std::filesystem::path out = o.out.empty() ? std::filesystem::path("out") / ("fly-" + sc.name) : std::filesystem::path(o.out);
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out)) {
    return Error{"", "--out " + out.string() + " exists and is not a directory"};
  }
  flight::FlightOptions fo;
  fo.exec = *exec;
  fo.seed = o.seed;
  fo.max_time_s = o.max_time_s;
  fo.popup_guard_m = o.popup_guard_m;
  const flight::Planner planner = o.planner == "exact" ? flight::exact_planner() : flight::icaco_planner();
  ProgressLine progress;
  progress.update("fly " + sc.name + ": planning and flying ...", true);
  if (sc.is_fleet()) {
    // Several vehicles: all in one loop (docs/flight.md#fleets).
    const Result<flight::FleetResult> f = flight::fly_fleet(sc, fo, planner);
    progress.clear();
    if (!f) {
      std::fprintf(stderr, "%s\n", f.error().to_string().c_str());
      return kExitNoPath;
    }
    std::fputs(flight::fleet_text(sc, *f).c_str(), stdout);
    if (auto w = flight::write_fleet_outputs(out, sc, *f, o.seed); !w) {
      std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
      return kExitBadInput;
    }
    std::fputs(("  wrote       " + out.string() + "/{summary.json, flight.svg, vehicle-<id>/...}\n").c_str(), stdout);
    return f->all_reached() && f->violations() == 0 && f->separation_violations == 0 ? kExitOk : kExitNoPath;
  }
  const Result<flight::FlightResult> r = flight::fly(sc, fo, planner);
  progress.clear();
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().to_string().c_str());
    return kExitNoPath;
  }
  std::fputs(flight::flight_text(sc, *r).c_str(), stdout);
  if (auto w = flight::write_flight_outputs(out, sc, *r, o.seed); !w) {
    std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
    return kExitBadInput;
  }
  std::fputs(flight::outputs_text(out).c_str(), stdout);
  if (!o.record.empty()) {
    const auto n = record_flight(o.record, sc, *r, o.seed, o.planner == "exact");
    if (!n) {
      std::fprintf(stderr, "%s\n", n.error().to_string().c_str());
      return kExitBadInput;
    }
    std::fprintf(stdout, "  recorded    %s (%llu messages)\n", o.record.c_str(), static_cast<unsigned long long>(*n));
  }
  return r->reached && r->violations == 0 ? kExitOk : kExitNoPath;
}

}  // namespace

Command add_fly_command(CLI::App& app) {
  auto o = std::make_shared<FlyOptions>();
  CLI::App* sub = app.add_subcommand(
      "fly", "Plan with ICACO and fly the plan with IDWA in closed loop (vehicle model, pop-ups), no DDS");
  sub->add_option("SCENARIO", o->scenario, "Scenario YAML file (docs/scenarios.md)")->required();
  sub->add_option("--seed", o->seed, "Seed of the global plan (replan k uses seed + k)")->capture_default_str();
  sub->add_option("--out", o->out, "Output directory (default out/fly-<scenario name>)");
  sub->add_option("--planner", o->planner, "Global planner: icaco (the paper's) | exact (Dijkstra)")
      ->check(CLI::IsMember({"icaco", "exact"}))
      ->capture_default_str();
  sub->add_option("--max-time", o->max_time_s, "Stop the flight after this many simulated seconds (default: automatic)")
      ->check(CLI::Range(1.0, 1e7));
  sub->add_option("--popup-guard", o->popup_guard_m,
                  "Defer a pop-up while the vehicle is within its radius plus this many metres (default 0: off, "
                  "every pop-up appears at its appear_s; docs/flight.md#pop-ups)")
      ->check(CLI::Range(0.0, 1e6));
  sub->add_option("--record", o->record,
                  "Also write the flight as hexnav's DDS topics into FILE.mcap (Foxglove replays it; docs/recording.md)");
  return {sub, [o] { return run_fly(*o); }};
}

}  // namespace hexnav::cli
