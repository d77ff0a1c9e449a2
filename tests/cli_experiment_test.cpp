// hexnav plan --reading and the experiments of the paper's readings: Table 3, paper terms, the
// sweeps, Table 4.
#include "cli_test_support.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <catch2/catch.hpp>

using namespace hexnav::cli_test;

TEST_CASE("hexnav plan --reading and --world: the reading is run and named, a bad one exits 2", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"plan", library_scenario("terrain-20").string(), "--reading", "paper-d1-degrees",
                             "--iterations", "5", "--json", (dir / "r.json").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  // The settings in the ICACO table's names: those the reading changes from the paper preset.
  CHECK(r.out.find("ants 51 (free/6); goal_distance_power 1, turn_angle_in_degrees on)") != std::string::npos);
  CHECK(r.out.find("algorithm icaco (reading paper-d1-degrees, ") != std::string::npos);  // not "preset default"
  const json j = json::parse(hexnav::test::read_text(dir / "r.json"));
  CHECK(j.at("reading") == "paper-d1-degrees");

  const auto c = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "caco", "--reading",
                             "caco-paper-die", "--iterations", "3"});
  INFO(c.err);
  CHECK(c.out.find("ants 55; eta_to_goal off, backtrack off)") != std::string::npos);
  CHECK(c.out.find("algorithm caco (reading caco-paper-die, ") != std::string::npos);
  // Without a reading CACO is hexnav's baseline (eta to the goal), not "the paper's settings".
  const auto b = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "caco", "--iterations", "3"});
  INFO(b.err);
  CHECK(b.out.find("algorithm caco (caco baseline, 3 iterations; ") != std::string::npos);
  CHECK(b.out.find("alpha 1, beta 7, rho 0.3, q 1, ants 50)") != std::string::npos);  // eta to the goal: the table's default
  CHECK(b.out.find("eta_to_goal") == std::string::npos);

  const auto bad = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "caco", "--reading", "paper"});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("not a reading of caco") != std::string::npos);
  CHECK(bad.err.find("caco-paper-die") != std::string::npos);

  // The paper's world blocks the threat cores: the exact optimum cannot get cheaper, and its
  // cells avoid every cell the world blocked.
  const auto h = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "exact", "--json",
                             (dir / "h.json").string()});
  const auto p = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "exact", "--world", "paper",
                             "--json", (dir / "p.json").string()});
  REQUIRE(h.status == 0);
  REQUIRE(p.status == 0);
  const double fh = json::parse(hexnav::test::read_text(dir / "h.json")).at("optimum").at("cost").get<double>();
  const double fp = json::parse(hexnav::test::read_text(dir / "p.json")).at("optimum").at("cost").get<double>();
  CHECK(fp >= fh - 1e-9);
  const auto free_cells = [](const std::string& out) {
    const auto at = out.find(" free cells");
    REQUIRE(at != std::string::npos);
    auto from = out.rfind(' ', at - 1);
    return std::stoi(out.substr(from + 1, at - from - 1));
  };
  CHECK(free_cells(p.out) < free_cells(h.out));
}

TEST_CASE("hexnav experiment readings writes Table 3 per reading and the verdicts", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "readings", "--runs", "1", "--jobs", "1", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "readings.md");
  for (const char* row : {"| ICACO paper |", "| ICACO paper-sigma |", "| ICACO paper-degrees |", "| ICACO paper-d1 |",
                          "| ICACO paper-die |", "| caco |", "| caco-paper |", "| caco-paper-die |"}) {
    INFO(row);
    CHECK(md.find(row) != std::string::npos);
  }
  CHECK(md.find("## paper world, 30 x 30") != std::string::npos);
  CHECK(md.find("## paper terms, 20 x 20") != std::string::npos);
  CHECK(md.find("## Verdict, claim by claim") != std::string::npos);
  CHECK(md.find("| Fig. 8: CACO fails to plan a feasible path (30 x 30) |") != std::string::npos);
  CHECK(md.find("| ICACO makes fewer turns than CACO (Table 3) |") != std::string::npos);
}

TEST_CASE("hexnav experiment paper-terms runs 20 qualifying maps per size and writes the distribution", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "paper-terms", "--runs", "1", "--jobs", "2", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "paper-terms.md");
  for (const char* h : {"## 20 x 20", "## 30 x 30", "## Distribution"}) {
    INFO(h);
    CHECK(md.find(h) != std::string::npos);
  }
  // 20 maps per size, each named by its generator seed, each a row of its size's table.
  std::size_t rows = 0;
  for (std::size_t at = md.find("| `paper-terms-"); at != std::string::npos; at = md.find("| `paper-terms-", at + 1)) ++rows;
  CHECK(rows == 40);
  CHECK(md.find("| 30 x 30 | paper |") != std::string::npos);
  CHECK(md.find("| 20 x 20 | default (tuned) |") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "paper-terms-20.svg"));
  CHECK(std::filesystem::exists(dir / "exp" / "paper-terms-30.svg"));
}

TEST_CASE("hexnav experiment sweeps writes the phi, psi, sigma, ants and 50 x 50 tables", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "sweeps", "--runs", "1", "--jobs", "1", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "sweeps.md");
  for (const char* h : {"## phi:", "## psi:", "## sigma:", "## ants:", "## 50 x 50"}) {
    INFO(h);
    CHECK(md.find(h) != std::string::npos);
  }
  CHECK(md.find("| ICACO paper, 355 ants (Table 2) |") != std::string::npos);
  CHECK(md.find("| `terrain-30` | default | 1/6 (113) |") != std::string::npos);
}

TEST_CASE("hexnav experiment table4 writes the table, the pictures and the flown scenarios", "[cli][fly]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "table4", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "table4.md");
  CHECK(md.find("| default | 20x20 | 3 |") != std::string::npos);
  CHECK(md.find("| default | 30x30 | 0 |") != std::string::npos);
  // Table 2's preset flies beside the default (the paper says it flew Table 2).
  CHECK(md.find("| paper (Table 2) | 30x30 | 3 |") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "table4-paper-terrain-30-popups-3.svg"));
  CHECK(md.find("paper cost") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "table4-terrain-30-popups-3.svg"));
  CHECK(std::filesystem::exists(dir / "exp" / "table4-terrain-30-popups-3-speed.svg"));
  // The scenario files written beside the table load, with their pop-ups.
  const auto s = hexnav::load_scenario(dir / "exp" / "table4-terrain-20-popups-2.yaml");
  REQUIRE(s.ok());
  CHECK(s->popups.size() == 2);
  // IDWA vs DWA on the same flights: plain DWA (no braking limit), DWA heading to the final goal
  // (eq. 16's heading, the paper's named change) and classic DWA (both), every scale and row.
  for (const char* row : {"| default, plain DWA | 20x20 | 3 |", "| default, DWA heading to goal | 20x20 | 0 |",
                          "| default, DWA heading to goal | 30x30 | 3 |", "| default, classic DWA | 20x20 | 1 |",
                          "| default, classic DWA | 30x30 | 3 |"}) {
    INFO(row);
    // Once in the paper's columns, once beyond them.
    const auto first = md.find(row);
    REQUIRE(first != std::string::npos);
    CHECK(md.find(row, first + 1) != std::string::npos);
  }
  // The variant is in the scenario file flown, so `hexnav fly` on it flies the same DWA.
  const auto uav_value = [](const hexnav::Scenario& sc, const std::string& key) -> std::optional<double> {
    for (const hexnav::UavOverride& o : sc.uav) {
      if (o.key == key) return o.value;
    }
    return std::nullopt;
  };
  const auto goal = hexnav::load_scenario(dir / "exp" / "table4-dwa-goal-terrain-30-popups-2.yaml");
  REQUIRE(goal.ok());
  CHECK(uav_value(*goal, "heading_to_goal") == 1.0);
  CHECK_FALSE(uav_value(*goal, "braking_limit").has_value());
  const auto classic = hexnav::load_scenario(dir / "exp" / "table4-classic-dwa-terrain-20-popups-3.yaml");
  REQUIRE(classic.ok());
  CHECK(uav_value(*classic, "heading_to_goal") == 1.0);
  CHECK(uav_value(*classic, "braking_limit") == 0.0);
  const auto plain = hexnav::load_scenario(dir / "exp" / "table4-dwa-terrain-20-popups-0.yaml");
  REQUIRE(plain.ok());
  CHECK(uav_value(*plain, "braking_limit") == 0.0);
  CHECK_FALSE(uav_value(*s, "heading_to_goal").has_value());
}

TEST_CASE("hexnav experiment: a scenario that does not load or a file it cannot write exits 2 naming it", "[cli][experiment][errors]") {
  TempDir dir;
  // A library whose first map of the grid experiment is broken at line 2: FILE:LINE, nothing written.
  std::filesystem::create_directories(dir / "lib");
  std::ofstream(dir / "lib" / "u-trap-20-square8.yaml") << "name: broken\ngrid: {rows: -3, cols: 20, spacing_m: 1000}\n";
  const auto r = run_hexnav({"experiment", "grid", "--runs", "1", "--scenarios", (dir / "lib").string(), "--out", (dir / "a").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find((dir / "lib" / "u-trap-20-square8.yaml").string() + ":2") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "a" / "grid.md"));
  // The Markdown's place taken by a directory: the write fails, naming the file.
  std::filesystem::create_directories(dir / "b" / "grid.md");
  const auto w = run_hexnav({"experiment", "grid", "--runs", "1", "--out", (dir / "b").string()});
  CHECK(w.status == 2);
  CHECK(w.err.find((dir / "b" / "grid.md").string()) != std::string::npos);
  CHECK(std::filesystem::exists(dir / "b" / "grid-u-trap-20.svg"));  // the pictures before it were written
}
