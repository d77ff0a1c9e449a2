#include "table4.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "hexnav/common/files.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/flight/report.hpp"
#include "hexnav/scengen/popups.hpp"
#include "report.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

struct PaperRow {
  double cost;
  double total_s;
  std::vector<double> subpaths;
};

// The paper's Table 4, for the side-by-side columns.
const PaperRow kPaper20[] = {{44.17, 139.56, {21.73, 24.09, 2.31, 69.68, 21.75}},
                             {43.75, 153.54, {21.73, 39.96, 2.24, 67, 22.61}},
                             {43.88, 167.91, {21.73, 39.96, 2.24, 80.74, 23.24}},
                             {45.07, 175.63, {21.73, 39.96, 2.24, 88.35, 23.35}}};
const PaperRow kPaper30[] = {{76.70, 235.62, {40.51, 36.22, 23, 26.03, 6.95, 87, 15.91}},
                             {77.35, 240.16, {40.51, 39.03, 22.53, 26.51, 6.96, 87.73, 16.89}},
                             {78.26, 266.58, {40.51, 55.54, 25.96, 25.4, 7.16, 95.82, 16.19}},
                             {79.07, 279.08, {40.51, 55.54, 25.96, 25.4, 7.16, 107.38, 17.13}}};

// ICACO alone (no IDWA): the vehicle follows the planned cells' polyline at cruise speed and
// does not react to pop-ups. Counts the pop-ups it is inside of after they appear (entered,
// or born on it) and the seconds spent inside, sampled every 0.1 s: what IDWA is there to remove.
struct CellFollowing {
  int incursions = 0;
  double inside_s = 0.0;
};
CellFollowing follow_cells(const Grid& grid, const std::vector<Cell>& cells, const std::vector<Popup>& popups,
                           double speed_mps) {
  CellFollowing out;
  if (cells.size() < 2 || speed_mps <= 0) return out;
  constexpr double kDt = 0.1;
  std::vector<bool> was_inside(popups.size(), false);
  std::vector<bool> counted(popups.size(), false);
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
    const Vec2 a = grid.center(cells[i]);
    const Vec2 b = grid.center(cells[i + 1]);
    const double len = distance(a, b);
    for (double s = 0.0; s < len; s += speed_mps * kDt, t += kDt) {
      const Vec2 p = a + (b - a) * (s / len);
      for (std::size_t k = 0; k < popups.size(); ++k) {
        const bool inside = t >= popups[k].appear_s && distance(p, popups[k].center_m) < popups[k].radius_m;
        if (inside) out.inside_s += kDt;
        if (inside && !was_inside[k] && !counted[k]) {
          ++out.incursions;
          counted[k] = true;
        }
        was_inside[k] = inside;
      }
    }
  }
  return out;
}

struct Job {
  std::vector<Cell> plan_cells;  // the global plan (ICACO alone flies it as is)
  double cruise_mps = 0.0;
  std::string preset;  // "default", "paper" (Table 2), or a DWA variant: "dwa", "dwa-goal", "classic-dwa"
  std::string map;    // scenario name in the library
  std::string scale;  // "20x20"
  int popups = 0;
  Scenario scenario;
  std::optional<flight::FlightResult> result;
  std::string error;
};

// The `uav:` overrides that make a preset's flights a DWA variant (none for IDWA).
std::vector<std::pair<std::string, double>> dwa_overrides(const std::string& preset) {
  if (preset == "dwa") return {{"braking_limit", 0.0}};
  if (preset == "dwa-goal") return {{"heading_to_goal", 1.0}};
  if (preset == "classic-dwa") return {{"braking_limit", 0.0}, {"heading_to_goal", 1.0}};
  return {};
}

std::string preset_label(const std::string& preset) {
  if (preset == "default") return "default";
  if (preset == "paper") return "paper (Table 2)";
  if (preset == "dwa") return "default, plain DWA";
  if (preset == "dwa-goal") return "default, DWA heading to goal";
  if (preset == "classic-dwa") return "default, classic DWA";
  return preset;
}

// Sets (or replaces) one `uav:` override of s.
void set_override(Scenario& s, const std::string& key, double value) {
  for (UavOverride& o : s.uav) {
    if (o.key == key) {
      o.value = value;
      return;
    }
  }
  s.uav.push_back({key, value, 0});
}

std::string join(const std::vector<double>& v, int decimals) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fixed(v[i], decimals);
  return s;
}

}  // namespace

Result<std::string> experiment_table4(const std::filesystem::path& scenario_dir, const std::filesystem::path& out_dir,
                                      std::uint64_t seed, int jobs, const std::function<void(const std::string&)>& progress) {
  const std::pair<const char*, const char*> maps[] = {{"terrain-20", "20x20"}, {"terrain-30", "30x30"}};
  // The default preset (the mission planner's) and Table 2's, which the paper says it flew.
  // Then the default preset's plan flown by three DWA variants, for IDWA vs DWA on the same
  // flights (docs/experiments.md#table4-table-4-figs-10-12-icaco-idwa-with-pop-up-threats):
  //  "dwa": no braking limit (IdwaConfig::braking_limit off: the window of eq. 12-13 alone);
  //  "dwa-goal": eq. 16's heading aimed at the final goal, not the next key node
  //    (IdwaConfig::heading_to_goal on), the change the paper names as its improvement of DWA;
  //  "classic-dwa": both, the classic DWA the paper improves on.
  const std::pair<std::string, planner::IcacoConfig> presets[] = {{"default", planner::IcacoConfig::defaults()},
                                                                  {"paper", planner::IcacoConfig::paper()},
                                                                  {"dwa", planner::IcacoConfig::defaults()},
                                                                  {"dwa-goal", planner::IcacoConfig::defaults()},
                                                                  {"classic-dwa", planner::IcacoConfig::defaults()}};
  std::vector<Job> work;
  for (const auto& [preset, config] : presets)
  for (const auto& [name, scale] : maps) {
    Result<Scenario> s = load_scenario(scenario_dir / (std::string(name) + ".yaml"));
    if (!s) return s.error();
    const auto cfg = executive::ExecutiveConfig::from_overrides(s->uav, s->source);
    if (!cfg) return cfg.error();
    // Pop-ups go across the global path the flight will fly (same planner, same seed), and
    // each row adds one to the row before, as in the paper.
    const flight::Plan plan = planner::icaco_planner(config)(s->map, s->cost_model(), s->start, s->goal, seed);
    if (plan.cells.empty()) return Error{s->source, "no global path: " + plan.message};
    scengen::PopupPlacement place;
    place.count = 3;
    place.cruise_speed_mps = cfg->limits.v_max_mps;
    auto pops = scengen::place_popups(*s, plan.cells, place, seed);
    if (!pops) return Error{s->source, "placing pop-ups: " + pops.error().to_string()};
    for (int k = 0; k <= 3; ++k) {
      Job j;
      j.preset = preset;
      j.plan_cells = plan.cells;
      j.cruise_mps = cfg->limits.v_max_mps;
      j.map = name;
      j.scale = scale;
      j.popups = k;
      j.scenario = *s;
      j.scenario.name = (preset == "default" ? "" : preset + "-") + std::string(name) + "-popups-" + std::to_string(k);
      j.scenario.popups.assign(pops->begin(), pops->begin() + k);
      // The DWA variants are `uav:` overrides of the scenario flown, so that `hexnav fly` on the
      // file written beside the table flies the same variant.
      for (const auto& [key, value] : dwa_overrides(preset)) set_override(j.scenario, key, value);
      work.push_back(std::move(j));
    }
  }

  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex mu;
  const auto worker = [&] {
    for (std::size_t i = next++; i < work.size(); i = next++) {
      Job& j = work[i];
      flight::FlightOptions fo;
      const auto exec = executive::ExecutiveConfig::from_overrides(j.scenario.uav, j.scenario.source);
      if (!exec) {
        std::lock_guard<std::mutex> lock(mu);
        j.error = exec.error().to_string();
        ++done;
        continue;
      }
      fo.exec = *exec;
      fo.seed = seed;
      auto r = flight::fly(j.scenario, fo,
                           planner::icaco_planner(j.preset == "paper" ? planner::IcacoConfig::paper()
                                                                      : planner::IcacoConfig::defaults()));
      std::lock_guard<std::mutex> lock(mu);
      if (r) j.result = std::move(r).value(); else j.error = r.error().to_string();
      const int n = ++done;
      if (progress) progress("table4: flight " + std::to_string(n) + "/" + std::to_string(work.size()));
    }
  };
  const int threads = std::clamp(jobs, 1, static_cast<int>(work.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

  std::vector<std::vector<std::string>> rows;
  std::vector<std::vector<std::string>> extra;
  std::string pictures;
  for (const Job& j : work) {
    if (!j.result) return Error{j.scenario.name, j.error};
    const flight::FlightResult& r = *j.result;
    const PaperRow& p = (j.scale == std::string("20x20") ? kPaper20 : kPaper30)[j.popups];
    const std::string preset = preset_label(j.preset);
    rows.push_back({preset, j.scale, std::to_string(j.popups), fixed(r.cost.cost, 2), fixed(p.cost, 2), fixed(r.total_time_s, 1),
                    fixed(p.total_s, 2), join(r.subpath_times_s, 1), join(p.subpaths, 2)});
    extra.push_back({preset, j.scale, std::to_string(j.popups), r.reached ? "yes" : "no", fixed(r.plan_metrics.cost.cost, 2),
                     fixed(r.cost.length_km, 2), fixed(r.min_clearance_m, 1),
                     std::isfinite(r.min_popup_clearance_m) ? fixed(r.min_popup_clearance_m, 1) : "-",
                     std::to_string(r.violations), std::to_string(r.replans), std::to_string(r.idwa.fallbacks),
                     fixed(r.cycle.p99_us, 0), r.end_reason, std::to_string(r.incursions)});
    const CellFollowing alone = follow_cells(j.scenario.map.grid(), j.plan_cells, j.scenario.popups, j.cruise_mps);
    extra.back().push_back(std::to_string(alone.incursions) + " (" + fixed(alone.inside_s, 1) + " s)");
    const std::string stem = "table4-" + j.scenario.name;
    for (const auto& [suffix, content] : {std::pair<std::string, std::string>{".svg", flight::flight_svg(j.scenario, r)},
                                          {"-speed.svg", flight::speed_svg(j.scenario, r)},
                                          {"-turn-rate.svg", flight::turn_rate_svg(j.scenario, r)},
                                          {".yaml", to_yaml(j.scenario)}}) {
      if (auto w = write_file_atomic(out_dir / (stem + suffix), content); !w) return w.error();
    }
    pictures += "### " + preset + ", " + j.scale + ", " + std::to_string(j.popups) + " pop-up" + (j.popups == 1 ? "" : "s") + "\n\n";
    pictures += "![" + stem + "](" + stem + ".svg)\n\n";
    if (j.popups == 3) {
      pictures += "![speed](" + stem + "-speed.svg)\n![turn rate](" + stem + "-turn-rate.svg)\n\n";
    }
  }
  std::string md = "# Table 4: ICACO-IDWA with pop-up threats\n\n";
  md += "Each scale flies the ICACO path (the default preset, Table 2's paper preset, which the paper says it "
        "used, and the default preset's path flown by three DWA variants: plain DWA, no braking limit of eq. 14-15; "
        "DWA heading to goal, eq. 16's heading term aimed at the final goal instead of the next key node; classic DWA, "
        "both; seed " + std::to_string(seed) +
        ") with IDWA (or the DWA variant) at 0.1 s, with 0, 1, 2 and 3 pop-ups placed by `place_popups` across that preset's own path (seed " +
        std::to_string(seed) + "; each row adds one to the row before). Costs are F of the flown trajectory; times are "
        "simulated seconds; sub-path i runs from key node i to i+1 (across replans). The scenario files flown are "
        "written beside this table (`table4-*.yaml`): `hexnav fly` on one reproduces its row. `hexnav experiment table4 --seed " +
        std::to_string(seed) + "`\n\n";
  md += markdown_table({"preset", "scale", "pop-ups", "cost", "paper cost", "total time (s)", "paper total (s)", "sub-path times (s)",
                        "paper sub-path times (s)"},
                       rows);
  md += "\nBeyond the paper:\n\n";
  md += markdown_table({"preset", "scale", "pop-ups", "reached", "planned F", "flown km", "min clearance (m)", "min to pop-ups (m)",
                        "violations", "replans", "IDWA fallbacks", "cycle p99 (us)", "end", "ICACO-IDWA incursions",
                        "ICACO alone: incursions (s inside)"},
                       extra);
  md += "\n*ICACO alone*: the same plan flown cell centre to cell centre at v_max with no IDWA and no replans "
        "(the paper says ICACO alone does not avoid a threat that appears): pop-ups it is inside of after they appear, "
        "and the seconds inside, sampled every 0.1 s. *ICACO-IDWA incursions*: pop-ups born on or too close to the "
        "flying vehicle (docs/flight.md#pop-ups).\n";
  md += "\n" + pictures;
  return md;
}

}  // namespace hexnav::cli
