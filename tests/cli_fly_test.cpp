// hexnav fly as a user runs it: its files, exit codes and errors.
#include "cli_test_support.hpp"

#include <catch2/catch.hpp>

using namespace hexnav::cli_test;

TEST_CASE("hexnav fly writes trajectory.csv, summary.json and the pictures, exit 0", "[cli][fly]") {
  TempDir dir;
  const auto r = run_hexnav({"fly", library_scenario("u-trap-20").string(), "--seed", "3", "--out", (dir / "f").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("reached the goal") != std::string::npos);
  const std::string csv = hexnav::test::read_text(dir / "f" / "trajectory.csv");
  CHECK(csv.rfind("t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath", 0) == 0);
  const json s = json::parse(hexnav::test::read_text(dir / "f" / "summary.json"));
  CHECK(s.at("reached") == true);
  CHECK(s.at("violations") == 0);
  CHECK(s.at("replans") == 0);
  CHECK(s.at("seed") == 3);
  CHECK(s.at("total_time_s").get<double>() > 0);
  CHECK(s.at("min_clearance_m").get<double>() > 0);
  CHECK(s.at("subpath_times_s").size() + 1 == s.at("plan").at("key_nodes").size());
  for (const char* f : {"flight.svg", "speed.svg", "turn_rate.svg"}) {
    INFO(f);
    CHECK(std::filesystem::file_size(dir / "f" / f) > 1000);
  }
}

TEST_CASE("hexnav fly: a flight that cannot reach the goal exits 1 and still writes its record", "[cli][fly]") {
  TempDir dir;
  // A pop-up over the goal, appearing early: no path, the executive holds.
  std::string text = kBase;
  text += "popups:\n  - name: on-goal\n    center_m: [5500, 3464]\n    radius_m: 900\n    appear_s: 5\n";
  std::ofstream(dir / "s.yaml") << text;
  const auto r = run_hexnav({"fly", (dir / "s.yaml").string(), "--out", (dir / "f").string()});
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  const json s = json::parse(hexnav::test::read_text(dir / "f" / "summary.json"));
  CHECK(s.at("reached") == false);
  CHECK(s.at("violations") == 0);
  CHECK(s.at("end_mode") == "holding");
  CHECK(s.at("end_reason").get<std::string>().find("no_path") != std::string::npos);
}

TEST_CASE("hexnav fly: bad uav parameters and bad flags exit 2 naming the problem, writing nothing", "[cli][fly]") {
  TempDir dir;
  std::ofstream(dir / "s.yaml") << std::string(kBase) + "uav:\n  v_max_mps: 40\n  turn_rate: 3\n";
  const auto r = run_hexnav({"fly", (dir / "s.yaml").string(), "--out", (dir / "f").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find("s.yaml:17: unknown uav parameter 'turn_rate'") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "f"));

  std::ofstream(dir / "t.yaml") << std::string(kBase) + "uav:\n  v_min_mps: 60\n";
  const auto t = run_hexnav({"fly", (dir / "t.yaml").string(), "--out", (dir / "g").string()});
  CHECK(t.status == 2);
  CHECK(t.err.find("t.yaml:16: uav.v_min_mps") != std::string::npos);

  const auto bad_planner = run_hexnav({"fly", library_scenario("u-trap-20").string(), "--planner", "astar"});
  CHECK(bad_planner.status == 2);
  std::ofstream(dir / "file") << "x";
  const auto not_dir = run_hexnav({"fly", library_scenario("u-trap-20").string(), "--out", (dir / "file").string()});
  CHECK(not_dir.status == 2);
  CHECK(not_dir.err.find("not a directory") != std::string::npos);
}
