// `hexnav experiment readings` (docs/experiments.md "readings"): Table 3 for every named
// reading of the paper's ICACO and every CACO baseline, on the library's maps, on the same maps
// in the paper's world (threat cores blocked) and on generated maps built in the paper's terms,
// then a verdict per claim of the paper naming the readings under which it holds.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "experiments.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/scengen/generator.hpp"
#include "hexnav/viz/chart_svg.hpp"

namespace hexnav::cli::experiments {

namespace {

struct ReadingMap {
  std::string name;    // the Context's scenario name
  std::string family;  // "library", "paper world", "paper terms"
  int scale = 20;
};

// Largest distance, in cells, from a path's cells to the start-goal segment.
double max_off_line_cells(const Scenario& s, const std::vector<Cell>& cells) {
  const Grid& g = s.map.grid();
  const Vec2 a = g.center(s.start);
  const Vec2 b = g.center(s.goal);
  const Vec2 ab = b - a;
  double worst = 0.0;
  for (const Cell& c : cells) {
    const Vec2 p = g.center(c);
    const double len2 = ab.dot(ab);
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, distance(p, a + ab * t));
  }
  return worst / g.spacing_m();
}

// A map in the paper's terms: a generated rows x rows hex map (obstacle density 0.2, three
// threat zones), its threat cores blocked (paper_world), whose exact optimum stays within
// 10 % of the start-goal distance of the centre line (eq. 10's differential search assumes
// it), but at least a cell off it (a straight free corridor tests nothing). nullopt when the
// generator seed gives no such map.
std::optional<Scenario> paper_terms_candidate(int rows, std::uint64_t seed) {
  scengen::GeneratorParams p;
  p.name = "paper-terms-" + std::to_string(rows);
  p.seed = seed;
  p.rows = rows;
  p.cols = rows;
  p.obstacle_density = 0.2;
  p.threat_count = 3;
  p.threat_radius_min_cells = 2.0;
  p.threat_radius_max_cells = 4.0;
  auto g = scengen::generate(p);
  if (!g) return std::nullopt;
  int open = 0;
  auto w = paper_world(*g, 0.5, &open);
  if (!w || open > 0) return std::nullopt;  // every core blocked, as in the paper
  const LoadedScenario ls(*w);
  const planner::Plan opt = planner::plan_exact(ls.problem(), {});
  if (opt.cells.empty()) return std::nullopt;
  const Grid& grid = w->map.grid();
  const double sg = distance(grid.center(w->start), grid.center(w->goal)) / grid.spacing_m();
  const double off = max_off_line_cells(*w, opt.cells);
  if (off > 0.1 * sg || off < 1.0) return std::nullopt;
  Scenario s = std::move(w).value();
  s.name = "paper-terms-" + std::to_string(rows) + " (generator seed " + std::to_string(seed) + ")";
  return s;
}

constexpr std::uint64_t kPaperTermsSeeds = 4000;

// The readings study's one map per size: the first generator seed from 1 that qualifies.
Result<Scenario> paper_terms_map(int rows) {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    if (auto s = paper_terms_candidate(rows, seed)) return std::move(*s);
  }
  return Error{"readings", "no generator seed in 1..400 gives a " + std::to_string(rows) + " x " + std::to_string(rows) +
                               " map whose optimum stays near the centre line",
               ErrorKind::not_found};
}

// The study's maps: the library's, their paper worlds and the generated ones, each put into ctx.
Result<std::vector<ReadingMap>> reading_maps(Context& ctx, const std::vector<int>& scales) {
  std::vector<ReadingMap> maps;
  for (int n : scales) {
    const std::string lib = "terrain-" + std::to_string(n);
    maps.push_back({lib, "library", n});
  }
  for (int n : scales) {
    const std::string lib = "terrain-" + std::to_string(n);
    const std::string name = lib + "-paper-world";
    if (!ctx.has_scenario(name)) {
      int open = 0;
      const Result<const LoadedScenario*> library = ctx.scenario(lib);
      if (!library) return library.error();
      auto w = paper_world((*library)->scenario(), 0.5, &open);
      if (!w) return w.error();
      std::optional<Scenario> world = std::move(w).value();
      world->name = lib + " paper world (" + std::to_string(open) + " core cells left open to keep the goal reachable)";
      ctx.put_scenario(name, std::move(*world));
    }
    maps.push_back({name, "paper world", n});
  }
  for (int n : scales) {
    const std::string name = "paper-terms-" + std::to_string(n);
    if (!ctx.has_scenario(name)) {
      Result<Scenario> generated = paper_terms_map(n);
      if (!generated) return generated.error();
      ctx.put_scenario(name, std::move(*generated));
    }
    maps.push_back({name, "paper terms", n});
  }
  return maps;
}


struct Row {
  PlannerSpec spec;
  std::string label;
  bool icaco = true;
};

std::vector<Row> reading_rows() {
  std::vector<Row> rows;
  for (const auto& r : planner::icaco_readings()) rows.push_back({reading_spec(Algo::icaco, r.name), std::string(r.name), true});
  rows.push_back({icaco_spec(Preset::defaults), "default (tuned)", true});
  for (const auto& r : planner::caco_readings()) rows.push_back({reading_spec(Algo::caco, r.name), std::string(r.name), false});
  return rows;
}


std::string join(const std::vector<std::string>& v) {
  if (v.empty()) return "holds under none";
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

double mean_or_inf(const std::optional<double>& v) { return v ? *v : kInf; }

}  // namespace

Result<std::string> experiment_readings(Context& ctx) {
  const auto& o = ctx.options();
  const std::vector<int> scales{20, 30};
  const Result<std::vector<ReadingMap>> made = reading_maps(ctx, scales);
  if (!made) return made.error();
  const std::vector<ReadingMap>& maps = *made;
  const std::vector<Row> rows = reading_rows();

  // stats[map][row]
  std::map<std::string, std::map<std::string, Stats>> st;
  std::string md = "# Readings: the paper's ICACO and CACO at their word\n\n";
  md += "Table 3 (30 runs in the paper) for every named reading of ICACO (docs/model.md \"Readings\") and every CACO "
        "baseline, 100 iterations each, " +
        settings_line(ctx) + " " + command_line(ctx, "readings") + "\n\n";
  md += "Maps: *library* (`terrain-20`, `terrain-30`: threats are passable disks with a cost); *paper world* (the "
        "same maps with every threat core, the cells within half a zone's radius, blocked, as the paper's rule C_R "
        "says, but for the cells whose blocking would cut the goal off, counted in the heading; the rest of the zone "
        "keeps its cost); *paper terms* (generated 20 x 20 and 30 x 30 hex maps, density "
        "0.2, three threats, cores blocked, whose exact optimum stays within 10 % of the start-goal distance of the "
        "centre line; the generator seed is in the heading).\n\n";
  md += "Columns: mean and sample variance of F over the runs with a path; *hits*: runs equal to the exact optimum "
        "(1e-9 relative); *turns*: mean turns; *failed walks*: ants that did not reach the goal (dead end, or the "
        "walk cap), in % of all walks; *paths*: runs that found a path.\n";
  for (const ReadingMap& m : maps) {
    const Result<const RunResult*> solved = ctx.optimum(m.name);
    if (!solved) return solved.error();
    const RunResult& opt = **solved;
    const double f_opt = opt.metrics.cost.cost;
    std::vector<std::vector<std::string>> table;
    for (const Row& r : rows) {
      const auto& runs = ctx.runs(m.name, r.spec, "readings: " + m.name + " " + r.label);
      const Stats s = stats_of(runs, f_opt);
      st[m.name][r.label] = s;
      table.push_back({std::string(r.icaco ? "ICACO " : "") + r.label, fixed(s.sum.mean, 2), fixed(s.sum.variance, 2),
                       std::to_string(s.sum.optimum_hits), fixed(s.sum.mean_turns, 2), fixed(s.sum.mean_gap_pct, 2),
                       fixed(s.failed_walk_pct, 1),
                       std::to_string(s.sum.with_path) + "/" + std::to_string(s.sum.runs), fixed(s.runtime_ms, 1)});
    }
    table.push_back({"exact optimum", fixed(f_opt, 2), "0", "-", std::to_string(opt.metrics.turns), "0", "-", "1/1", "-"});
    md += "\n## " + m.family + ", " + std::to_string(m.scale) + " x " + std::to_string(m.scale) + ": `" +
          (*ctx.scenario(m.name))->scenario().name + "`\n\n";  // loaded by optimum()
    md += markdown_table({"reading", "mean", "variance", "hits", "turns", "gap %", "failed walks %", "paths", "ms/run"},
                         table);
  }

  // Fig. 6's ranges, per ICACO reading, on each family's 20 x 20 map: Table 1's base (alpha 1,
  // beta 7, rho 0.3, 55 ants) with one parameter at a time on the ends and middle of the range.
  const int sweep_runs = std::max(1, o.runs / 3);
  struct Value {
    std::string param;
    double v;
  };
  const std::vector<Value> values{{"alpha", 1.0}, {"alpha", 1.5}, {"alpha", 2.0}, {"beta", 5.0}, {"beta", 6.5},
                                  {"beta", 8.0},  {"rho", 0.3},   {"rho", 0.45},  {"rho", 0.6}};
  std::map<std::string, std::map<std::string, std::pair<int, int>>> range_hits;  // [map][reading] = (values hit, values)
  std::vector<std::vector<std::string>> fig6;
  for (const ReadingMap& m : maps) {
    if (m.scale != scales.front()) continue;
    const double f_opt = (*ctx.optimum(m.name))->metrics.cost.cost;  // solved in the table above
    for (const Row& r : rows) {
      if (!r.icaco) continue;
      int hit_values = 0;
      int total_hits = 0;
      std::string worst;
      for (const Value& v : values) {
        PlannerSpec spec = r.spec;
        spec.alpha = 1.0;
        spec.beta = 7.0;
        spec.rho = 0.3;
        spec.ants = 55;
        if (v.param == "alpha") spec.alpha = v.v;
        if (v.param == "beta") spec.beta = v.v;
        if (v.param == "rho") spec.rho = v.v;
        const auto& runs = ctx.runs_n(m.name, spec, sweep_runs,
                                      "readings fig. 6: " + m.name + " " + r.label + " " + v.param + " " + fixed(v.v, 2));
        const Summary s = summarize(runs, f_opt);
        total_hits += s.optimum_hits;
        if (s.optimum_hits > 0) {
          ++hit_values;
        } else if (worst.empty()) {
          worst = v.param + " " + viz::format_number(v.v, 2);
        }
      }
      range_hits[m.name][r.label] = {hit_values, static_cast<int>(values.size())};
      fig6.push_back({m.family + " `" + m.name + "`", r.label,
                      std::to_string(hit_values) + "/" + std::to_string(values.size()),
                      std::to_string(total_hits) + "/" + std::to_string(sweep_runs * static_cast<int>(values.size())),
                      worst.empty() ? "-" : worst});
    }
  }
  md += "\n## Fig. 6's ranges per reading\n\n";
  md += "Each 20 x 20 map, each ICACO reading with Table 1's base (alpha 1, beta 7, rho 0.3, 55 ants; the default "
        "preset keeps its extensions) and one of alpha in {1, 1.5, 2}, beta in {5, 6.5, 8}, rho in {0.3, 0.45, 0.6}; " +
        std::to_string(sweep_runs) + " runs per value (seeds " + std::to_string(o.seed) + ".." +
        std::to_string(o.seed + static_cast<std::uint64_t>(sweep_runs) - 1) +
        "). *Values that hit*: values at which at least one run found the exact optimum.\n\n";
  md += markdown_table({"map", "reading", "values that hit", "hits / runs", "first value with no hit"}, fig6);

  // ---- verdicts ---------------------------------------------------------------------------
  const std::vector<std::string> families{"library", "paper world", "paper terms"};
  const auto family_maps = [&](const std::string& f) {
    std::vector<const ReadingMap*> v;
    for (const ReadingMap& m : maps) {
      if (m.family == f) v.push_back(&m);
    }
    return v;
  };
  std::vector<std::string> caco_names;
  for (const Row& r : rows) {
    if (!r.icaco) caco_names.push_back(r.label);
  }
  std::vector<std::vector<std::string>> verdict;
  for (const std::string& f : families) {
    const auto fm = family_maps(f);
    const std::string where = f + " (" + std::to_string(fm.size()) + " maps)";
    // 1. ICACO beats CACO: lower mean and variance than the baseline on every map of the family.
    for (const std::string& caco : {std::string("caco-paper"), std::string("caco")}) {
      std::vector<std::string> beats;
      std::vector<std::string> fewer;
      for (const Row& r : rows) {
        if (!r.icaco) continue;
        bool b = true;
        bool strictly = false;
        bool t = true;
        for (const ReadingMap* m : fm) {
          const Stats& a = st[m->name][r.label];
          const Stats& c = st[m->name][caco];
          // Not worse on any map (a tie at the optimum is not worse), lower mean on at least one.
          b = b && a.sum.with_path == a.sum.runs && mean_or_inf(a.sum.mean) <= mean_or_inf(c.sum.mean) + 1e-9 &&
              mean_or_inf(a.sum.variance) <= mean_or_inf(c.sum.variance) + 1e-9;
          strictly = strictly || mean_or_inf(a.sum.mean) < mean_or_inf(c.sum.mean) - 1e-9;
          t = t && mean_or_inf(a.sum.mean_turns) < mean_or_inf(c.sum.mean_turns);
        }
        if (b && strictly) beats.push_back(r.label);
        if (t) fewer.push_back(r.label);
      }
      verdict.push_back({"ICACO beats CACO (lower mean and variance, Table 3)", where, caco, join(beats)});
      verdict.push_back({"ICACO makes fewer turns than CACO (Table 3)", where, caco, join(fewer)});
    }
    // 2. 30/30 hits at 20 x 20 and 26/30 at 30 x 30 (scaled to the run count).
    std::vector<std::string> hits;
    for (const Row& r : rows) {
      if (!r.icaco) continue;
      bool ok = true;
      for (const ReadingMap* m : fm) {
        const Stats& a = st[m->name][r.label];
        const int need = m->scale == 20 ? a.sum.runs : (26 * a.sum.runs + 29) / 30;
        ok = ok && a.sum.optimum_hits >= need;
      }
      if (ok) hits.push_back(r.label);
    }
    verdict.push_back({"ICACO hits the optimum 30/30 (20 x 20) and 26/30 (30 x 30)", where, "-", join(hits)});
    // 3. Fig. 8: CACO fails to plan a feasible path on 30 x 30 (some run ends without one).
    std::vector<std::string> deadlock;
    for (const std::string& caco : caco_names) {
      for (const ReadingMap* m : fm) {
        if (m->scale != scales.back()) continue;
        const Stats& c = st[m->name][caco];
        if (c.sum.with_path < c.sum.runs) {
          deadlock.push_back(caco + " (" + std::to_string(c.sum.runs - c.sum.with_path) + "/" +
                             std::to_string(c.sum.runs) + " runs without a path)");
        }
      }
    }
    verdict.push_back({"Fig. 8: CACO fails to plan a feasible path (30 x 30)", where, "CACO baselines", join(deadlock)});
    // 4. Fig. 6: every value in alpha [1, 2], beta [5, 8], rho [0.3, 0.6] finds the optimum.
    std::vector<std::string> ranges;
    for (const ReadingMap* m : fm) {
      if (m->scale != scales.front()) continue;
      for (const Row& r : rows) {
        if (!r.icaco) continue;
        const auto [hit, total] = range_hits[m->name][r.label];
        if (hit == total) ranges.push_back(r.label);
      }
    }
    verdict.push_back({"Fig. 6: alpha in [1, 2], beta in [5, 8], rho in [0.3, 0.6] find the optimum (20 x 20)", where,
                       "-", join(ranges)});
  }
  md += "\n## Verdict, claim by claim\n\n";
  md += "A claim *holds under* a reading when it holds on every map of the family (both scales). *Beats*: on every "
        "map of the family a path in every run, mean and variance not above the baseline's (a tie at the optimum is "
        "not worse), and a lower mean on at least one. \"default (tuned)\" is hexnav's preset, not a reading of the "
        "paper, and is listed for scale.\n\n";
  md += markdown_table({"claim", "maps", "against", "holds under"}, verdict);
  return md;
}

// ---- paper terms: the distribution over many maps ------------------------------------------

Result<std::string> experiment_paper_terms(Context& ctx) {
  const auto& o = ctx.options();
  constexpr int kMaps = 20;
  const std::vector<int> scales{20, 30};
  struct Reading {
    std::string label;
    PlannerSpec spec;
  };
  const std::vector<Reading> readings{{"paper", reading_spec(Algo::icaco, "paper")},
                                      {"paper-degrees", reading_spec(Algo::icaco, "paper-degrees")},
                                      {"default (tuned)", icaco_spec(Preset::defaults)},
                                      {"caco", reading_spec(Algo::caco, "caco")}};
  std::string md = "# Paper terms: ICACO's hit counts over " + std::to_string(kMaps) + " maps per size\n\n";
  md += "The first " + std::to_string(kMaps) +
        " generator seeds (from 1) per size whose map qualifies as *in the paper's terms* (hex, density 0.2, three "
        "threats with their cores blocked, the exact optimum within 10 % of the start-goal distance of the centre "
        "line and at least one cell off it; the readings study uses the first one), " +
        settings_line(ctx) + " " + command_line(ctx, "paper-terms") +
        " The paper's Table 3 reports ICACO 30/30 hits at 20 x 20 and 26/30 at 30 x 30, with 4 and 6 turns.\n";
  std::vector<std::vector<std::string>> summary;
  for (const int n : scales) {
    std::vector<std::string> names;
    for (std::uint64_t seed = 1; seed <= kPaperTermsSeeds && static_cast<int>(names.size()) < kMaps; ++seed) {
      const std::string name = "paper-terms-" + std::to_string(n) + "-seed-" + std::to_string(seed);
      if (!ctx.has_scenario(name)) {
        auto s = paper_terms_candidate(n, seed);
        if (!s) continue;
        ctx.put_scenario(name, std::move(*s));
      }
      names.push_back(name);
    }
    if (static_cast<int>(names.size()) < kMaps) {
      return Error{"paper-terms",
                   "only " + std::to_string(names.size()) + " of generator seeds 1.." + std::to_string(kPaperTermsSeeds) +
                       " qualify at " + std::to_string(n) + " x " + std::to_string(n),
                   ErrorKind::not_found};
    }
    const int need = n == 20 ? o.runs : (26 * o.runs + 29) / 30;  // the paper's count, scaled to --runs
    std::vector<std::vector<std::string>> table;
    std::map<std::string, std::vector<double>> hits_of;   // per reading, one entry per map
    std::map<std::string, std::vector<double>> gap_of;    // mean gap %, per map
    std::map<std::string, std::vector<double>> turns_of;  // mean turns / fewest turns, per map
    std::map<std::string, int> paper_count;                // maps reaching the paper's hit count
    std::vector<double> fewest;
    for (const std::string& name : names) {
      const Result<const RunResult*> solved = ctx.optimum(name);
      if (!solved) return solved.error();
      const RunResult& opt = **solved;
      const double f_opt = opt.metrics.cost.cost;
      fewest.push_back(opt.metrics.turns);
      std::vector<std::string> row{"`" + (*ctx.scenario(name))->scenario().name + "`", fixed(f_opt, 2),
                                   std::to_string(opt.metrics.turns)};
      for (const Reading& r : readings) {
        const Summary sum = summarize(ctx.runs(name, r.spec, "paper-terms: " + name + " " + r.label), f_opt);
        hits_of[r.label].push_back(sum.optimum_hits);
        gap_of[r.label].push_back(sum.mean_gap_pct.value_or(kInf));
        turns_of[r.label].push_back(sum.mean_turns.value_or(kInf) / std::max(1, opt.metrics.turns));
        if (sum.optimum_hits >= need) ++paper_count[r.label];
        row.push_back(std::to_string(sum.optimum_hits) + " / " + fixed(sum.mean_turns, 1));
      }
      table.push_back(std::move(row));
    }
    std::vector<std::string> header{"map", "optimum F", "fewest turns"};
    for (const Reading& r : readings) header.push_back(r.label + ": hits / turns");
    md += "\n## " + std::to_string(n) + " x " + std::to_string(n) + "\n\n";
    md += markdown_table(header, table);
    // The distribution: hits per map sorted, as a picture.
    std::vector<viz::Series> series;
    for (const Reading& r : readings) {
      viz::Series sr;
      sr.label = r.label;
      std::vector<double> h = hits_of[r.label];
      std::sort(h.begin(), h.end());
      for (std::size_t k = 0; k < h.size(); ++k) {
        sr.x.push_back(static_cast<double>(k + 1));
        sr.y.push_back(h[k]);
      }
      series.push_back(std::move(sr));
    }
    viz::ChartOptions co;
    co.title = "Optimum hits per map, " + std::to_string(n) + " x " + std::to_string(n) + ", maps sorted by hits";
    co.x_label = "map (sorted)";
    co.y_label = "hits of " + std::to_string(o.runs);
    co.y_min = 0;
    co.y_max = o.runs;
    const std::string svg = "paper-terms-" + std::to_string(n) + ".svg";
    if (const Result<void> w = ctx.write(svg, viz::render_line_chart_svg(series, co)); !w.ok()) return w.error();
    md += "\n![hits per map](" + svg + ")\n";
    const auto quartiles = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      const auto at = [&](double q) { return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))]; };
      return fixed(at(0), 0) + " / " + fixed(at(0.25), 0) + " / " + fixed(at(0.5), 0) + " / " + fixed(at(0.75), 0) +
             " / " + fixed(at(1), 0);
    };
    const auto mean = [](const std::vector<double>& v) {
      double t = 0;
      for (double x : v) t += x;
      return v.empty() ? 0.0 : t / static_cast<double>(v.size());
    };
    for (const Reading& r : readings) {
      summary.push_back({std::to_string(n) + " x " + std::to_string(n), r.label, quartiles(hits_of[r.label]),
                         std::to_string(paper_count[r.label]) + "/" + std::to_string(names.size()),
                         fixed(mean(gap_of[r.label]), 2), fixed(mean(turns_of[r.label]), 2)});
    }
    summary.push_back({std::to_string(n) + " x " + std::to_string(n), "exact (fewest turns)", "-", "-", "0",
                       "1 (mean " + fixed(mean(fewest), 2) + " turns)"});
  }
  md += "\n## Distribution\n\n";
  md += "*Hits*: min / first quartile / median / third quartile / max over the maps of the runs at the exact "
        "optimum (1e-9 relative). *Maps at the paper's count*: maps with at least " + std::to_string(o.runs) +
        " (20 x 20) or " + std::to_string((26 * o.runs + 29) / 30) +
        " (30 x 30) hits. *Gap*: mean over maps of the mean gap to the optimum. *Turns*: mean over maps of the mean "
        "turns over the fewest turns of an optimal path.\n\n";
  md += markdown_table({"size", "reading", "hits (min / q1 / median / q3 / max)", "maps at the paper's count", "gap %",
                        "turns / fewest"},
                       summary);
  return md;
}

}  // namespace hexnav::cli::experiments
