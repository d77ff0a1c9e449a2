#pragma once

#include <algorithm>

// What the DDS integration tests share (mission_dds_test.cpp, security_dds_test.cpp,
// failsafe_dds_test.cpp): the
// services as processes on one domain, hexnav fly's reference flight, the comparison.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

namespace hexnav::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;


inline fs::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? fs::path(s) : fs::current_path();
}
inline fs::path bin(const std::string& name) { return fs::path(HEXNAV_BIN_DIR) / name; }
inline std::string scenario(const std::string& name) { return (source_dir() / "sim" / "scenarios" / (name + ".yaml")).string(); }

// The Cyclone config of the test process and every child: deploy/cyclonedds-loopback.xml, or
// the file HEXNAV_TEST_DDS_CONFIG names (relative to the source tree): the suite's "plain" runs
// (CTest *_plain) fly tests/dds/cyclonedds-plain.xml, a user's config with Cyclone's own timing.
// Loopback only either way (docs/platform.md). Without DDS Security, asked for explicitly
// (HEXNAV_PLAIN=1: the services and hexnav mission refuse to run unsecured otherwise,
// docs/security.md#fail-closed), so the tests not about security do not pay for it; a service
// given --security, or hexnav mission --secure, still runs secured.
inline const char* kTestConfigEnv = "HEXNAV_TEST_DDS_CONFIG";
inline bool other_config() {
  const char* c = std::getenv(kTestConfigEnv);
  return c != nullptr && *c != '\0';
}
inline std::map<std::string, std::string> dds_env() {
  const fs::path cfg = other_config() ? source_dir() / std::getenv(kTestConfigEnv) : source_dir() / "deploy" / "cyclonedds-loopback.xml";
  return {{"CYCLONEDDS_URI", "file://" + cfg.string()}, {"HEXNAV_PLAIN", "1"}};
}
// A case's DDS domain: `builtin` on the default config, `other` when HEXNAV_TEST_DDS_CONFIG is
// set (the plain runs go beside the default ones under ctest -j: their own domains, 210..229).
inline int test_domain(int builtin, int other) { return other_config() ? other : builtin; }

struct Services {
  explicit Services(int domain_id) : domain(domain_id) { ::setenv("CYCLONEDDS_URI", dds_env().begin()->second.c_str(), 1); }

  std::unique_ptr<Process> planner(const std::string& log = "planner.log", std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--domain", std::to_string(domain)};
    // Replans without a wall-clock cut, so that flights compared with hexnav fly's do not depend
    // on how loaded the machine is (as hexnav mission --lockstep runs it); a test can ask for one.
    if (std::find(extra.begin(), extra.end(), "--replan-deadline-ms") == extra.end()) args.insert(args.end(), {"--replan-deadline-ms", "0"});
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(bin("hexnav-mission-planner"), args, dir / log, dds_env());
  }
  std::unique_ptr<Process> executive(std::vector<std::string> extra = {"--lockstep"}, const std::string& log = "executive.log") {
    std::vector<std::string> args{"--domain", std::to_string(domain), "--rt-priority", "0", "--no-mlock"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(bin("hexnav-executive"), args, dir / log, dds_env());
  }
  std::unique_ptr<Process> sim(const std::string& scen, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{scen, "--domain", std::to_string(domain), "--seed", "1", "--out", (dir / "mission").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(bin("hexnav-sim"), args, dir / "sim.log", dds_env());
  }
  // hexnav fly on the same scenario and seed: the reference trajectory.
  fs::path fly(const std::string& scen) {
    Process p(bin("hexnav"), {"fly", scen, "--seed", "1", "--out", (dir / "fly").string()}, dir / "fly.log", dds_env());
    const auto st = p.wait_exit(120s);
    REQUIRE(st.has_value());
    return dir / "fly";
  }
  std::string logs() {
    std::string all;
    for (const char* f : {"planner.log", "planner2.log", "executive.log", "executive2.log", "executive3.log", "sim.log", "mission.log"}) {
      if (fs::exists(dir / f)) all += std::string("---- ") + f + "\n" + read_text(dir / f) + "\n";
    }
    return all;
  }

  int domain;
  TempDir dir;
};

inline json summary(const fs::path& out) { return json::parse(read_text(out / "summary.json")); }

// The same flight: byte-identical trajectory.csv, and the Table-4 numbers of summary.json.
inline void check_same_flight(const fs::path& mission, const fs::path& fly) {
  const std::string a = read_text(mission / "trajectory.csv");
  const std::string b = read_text(fly / "trajectory.csv");
  REQUIRE_FALSE(a.empty());
  CHECK(a.size() == b.size());
  CHECK(a == b);
  const json m = summary(mission);
  const json f = summary(fly);
  for (const char* k : {"reached", "cost", "total_time_s", "subpath_times_s", "min_clearance_m", "violations", "replans"}) {
    INFO(k);
    CHECK(m.at(k) == f.at(k));
  }
  // Plan 1's and each replan answer's certificate, through GlobalPath, as hexnav fly's planner calls gave them.
  CHECK(m.at("plan").at("gap_pct") == f.at("plan").at("gap_pct"));
  const json& me = m.at("replan_events");
  const json& fe = f.at("replan_events");
  REQUIRE(me.size() == fe.size());
  for (std::size_t i = 0; i < me.size(); ++i) {
    INFO("replan event " << i);
    CHECK(me[i].at("gap_pct") == fe[i].at("gap_pct"));
    CHECK(me[i].at("deadline_hit") == fe[i].at("deadline_hit"));
  }
}

// Polls until pred() holds or timeout; true when it held.
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

// The mode column of a trajectory.csv, by time.
struct CsvRow {
  double t_s;
  std::string mode;
};
inline std::vector<CsvRow> modes(const fs::path& csv) {
  std::istringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);  // header: t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath,mode,...
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (f.size() >= 8) rows.push_back({std::stod(f[0]), f[7]});
  }
  return rows;
}

}  // namespace hexnav::test
