// `hexnav import plan` and `hexnav export` (docs/cli.md#hexnav-import-plan, #hexnav-export):
// QGroundControl plans in; QGroundControl, GeoJSON and KML out.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/geoio/geojson.hpp"
#include "hexnav/geoio/qgc_plan.hpp"
#include "hexnav/mission_planner/replan.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

// The file's bytes, or an io Error at the file ("cannot read it").
Result<std::string> read_whole(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string(), "cannot read it", ErrorKind::io};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{file.string(), "cannot read it", ErrorKind::io};
  return text.str();
}

struct ImportOptions {
  std::string plan;
  double spacing_m = 0.0;
  std::string layout = "hex";
  std::string out;
  std::string name;
};

bool is_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-';
  });
}

Result<int> run_import(const ImportOptions& o) {
  const auto text = read_whole(o.plan);
  if (!text) {
    std::fprintf(stderr, "%s: cannot read the plan file\n", o.plan.c_str());
    return kExitBadInput;
  }
  geoio::PlanImportOptions io;
  io.spacing_m = o.spacing_m;
  io.layout = o.layout == "square8" ? Layout::square8 : Layout::hex;
  io.name = o.name.empty() ? std::filesystem::path(o.out).stem().string() : o.name;
  if (!is_name(io.name)) return Error{"--name " + io.name, "a scenario name is letters, digits, '_', '.' and '-'"};
  const auto r = geoio::import_qgc_plan(*text, o.plan, io);
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().to_string().c_str());
    return kExitBadInput;
  }
  if (!r->unused.empty()) std::fprintf(stderr, "hexnav import plan: warning: %s\n", geoio::unused_text(r->unused).c_str());
  const Scenario& s = r->scenario;
  const std::string yaml = "# Imported from " + std::filesystem::path(o.plan).filename().string() + " by hexnav import plan --spacing " +
                           fmt::format("{}", o.spacing_m) + " --layout " + o.layout + " (docs/scenarios.md#qgroundcontrol-plans).\n" +
                           to_yaml(s);
  if (auto w = write_file_atomic(o.out, yaml); !w) {
    std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
    return kExitBadInput;
  }
  std::printf("imported %s: %d x %d %s grid, spacing %g m, %d free cells, start %s, goal %s, %zu fences, %zu threats\n  wrote %s\n",
              o.plan.c_str(), s.map.grid().rows(), s.map.grid().cols(), std::string(to_string(s.map.grid().layout())).c_str(),
              s.map.grid().spacing_m(), s.map.free_count(), to_string(s.start).c_str(), to_string(s.goal).c_str(), s.fences.size(),
              s.threats.size(), o.out.c_str());
  return kExitOk;
}

struct ExportOptions {
  std::string scenario;
  std::string out;
  std::string flight;
  std::uint64_t seed = 1;
};

// A flight's plan (summary.json: plan.cells, plan.key_nodes) and trajectory (trajectory.csv: x_m, y_m).
Result<geoio::MissionGeometry> read_flight(const std::filesystem::path& dir) {
  geoio::MissionGeometry m;
  const auto summary = read_whole(dir / "summary.json");
  if (!summary)
    return Error{(dir / "summary.json").string(), "cannot read it (give --flight the --out directory of hexnav fly or mission)", ErrorKind::io};
  try {
    const auto j = nlohmann::json::parse(*summary);
    for (const auto& c : j.at("plan").at("cells")) m.plan_cells.push_back({c.at(0).get<int>(), c.at(1).get<int>()});
    for (const auto& c : j.at("plan").at("key_nodes")) m.key_nodes.push_back({c.at(0).get<int>(), c.at(1).get<int>()});
  } catch (const nlohmann::json::exception& e) {
    return Error{(dir / "summary.json").string(), std::string("not a flight summary (plan.cells, plan.key_nodes): ") + e.what()};
  }
  const std::filesystem::path csv_file = dir / "trajectory.csv";
  std::ifstream csv(csv_file);
  if (!csv) return Error{csv_file.string(), "cannot read it"};
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream hs(line); std::getline(hs, line, ',');) header.push_back(line);
  const auto column = [&](const char* name) { return std::find(header.begin(), header.end(), name) - header.begin(); };
  const auto xi = static_cast<std::size_t>(column("x_m")), yi = static_cast<std::size_t>(column("y_m"));
  if (xi >= header.size() || yi >= header.size()) return Error{csv_file.string() + ":1", "no x_m, y_m columns"};
  int n = 1;
  while (std::getline(csv, line)) {
    ++n;
    std::vector<std::string> cols;
    for (std::stringstream ls(line); std::getline(ls, line, ',');) cols.push_back(line);
    try {
      m.trajectory_m.push_back({std::stod(cols.at(xi)), std::stod(cols.at(yi))});
    } catch (const std::exception&) {
      return Error{csv_file.string() + ":" + std::to_string(n), "x_m, y_m must be numbers"};
    }
  }
  return m;
}

Result<int> run_export(const ExportOptions& o) {
  const Result<Scenario> s = load_scenario(o.scenario);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
    return kExitBadInput;
  }
  if (!s->origin) {
    std::fprintf(stderr, "%s: the scenario has no origin: (docs/scenarios.md#geodetic-origin), so it has no place on the Earth to export\n",
                 o.scenario.c_str());
    return kExitBadInput;
  }
  if (s->is_fleet()) return Error{"", "hexnav export takes one-vehicle scenarios (this one has vehicles:)"};
  geoio::MissionGeometry m;
  if (!o.flight.empty()) {
    auto f = read_flight(o.flight);
    if (!f) {
      std::fprintf(stderr, "%s\n", f.error().to_string().c_str());
      return kExitBadInput;
    }
    m = std::move(*f);
  } else {
    const planner::Plan a = planner::icaco_planner()(s->map, s->cost_model(), s->start, s->goal, o.seed);
    if (a.cells.empty()) {
      std::fprintf(stderr, "%s: no path: %s\n", o.scenario.c_str(), a.message.c_str());
      return kExitNoPath;
    }
    m.plan_cells = a.cells;
    m.key_nodes = key_nodes(s->map.grid(), a.cells);
  }
  const std::filesystem::path out(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return Error{"--out " + out.string(), ec.message(), ErrorKind::io};
  const std::pair<const char*, std::string> files[] = {
      {"plan.plan", geoio::to_qgc_plan(*s, m.key_nodes.empty() ? std::vector<Cell>{s->start, s->goal} : m.key_nodes)},
      {"mission.geojson", geoio::to_geojson(*s, m)},
      {"mission.kml", geoio::to_kml(*s, m)},
  };
  for (const auto& [name, content] : files) {
    if (auto w = write_file_atomic(out / name, content); !w) {
      std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
      return kExitBadInput;
    }
  }
  std::printf("exported %s: %zu key nodes, %zu trajectory points\n  wrote %s/{plan.plan, mission.geojson, mission.kml}\n", s->name.c_str(),
              m.key_nodes.size(), m.trajectory_m.size(), out.string().c_str());
  return kExitOk;
}

}  // namespace

Command add_import_command(CLI::App& app) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand("import", "Make a scenario from another tool's mission file");
  sub->require_subcommand(1);
  CLI::App* plan = sub->add_subcommand("plan", "A QGroundControl .plan: home -> origin and start, last waypoint -> goal, geofences -> obstacles");
  plan->add_option("PLAN", o->plan, "QGroundControl plan file (JSON, fileType Plan, version 1)")->required();
  plan->add_option("--spacing", o->spacing_m, "Grid spacing in metres (centre-to-centre of adjacent cells)")->required()->check(CLI::Range(0.01, 1e6));
  plan->add_option("--layout", o->layout, "Grid layout")->check(CLI::IsMember({"hex", "square8"}))->capture_default_str();
  plan->add_option("--out", o->out, "Scenario YAML file to write")->required();
  plan->add_option("--name", o->name, "Scenario name (default: the --out file's stem)");
  return {sub, [o] { return run_import(*o); }};
}

Command add_export_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand("export", "Write a scenario's plan (and a flight) as QGroundControl .plan, GeoJSON and KML");
  sub->add_option("SCENARIO", o->scenario, "Scenario YAML file with an origin: (docs/scenarios.md)")->required();
  sub->add_option("--out", o->out, "Output directory")->required();
  sub->add_option("--flight", o->flight, "A hexnav fly / mission --out directory: its plan and trajectory (default: plan with ICACO)");
  sub->add_option("--seed", o->seed, "Seed of the ICACO plan when no --flight is given")->capture_default_str();
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace hexnav::cli
