#pragma once

// What the fleet DDS tests share (fleet_dds_test.cpp, fleet_realtime_dds_test.cpp): the logs of
// every executive, hexnav fly's fleet, the comparison.

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <string>
#include <vector>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "process.hpp"
#include "services.hpp"


namespace hexnav::test {


inline std::string fleet_logs(Services& s, const fs::path& logs, int vehicles) {
  std::string all = s.logs();
  for (int id = 1; id <= vehicles; ++id) {
    for (const std::string& f : {"executive-" + std::to_string(id) + ".log", "executive-" + std::to_string(id) + "-restarted.log"}) {
      for (const fs::path& p : {logs / f, s.dir / f}) {
        if (fs::exists(p)) all += "---- " + p.string() + "\n" + read_text(p) + "\n";
      }
    }
  }
  return all;
}

// hexnav fly on a fleet: the reference.
inline fs::path fly_fleet(Services& s, const std::string& scen) {
  Process p(bin("hexnav"), {"fly", scen, "--seed", "1", "--out", (s.dir / "fly").string()}, s.dir / "fly.log", dds_env());
  const auto st = p.wait_exit(300s);
  INFO(read_text(s.dir / "fly.log"));
  REQUIRE(st.has_value());
  REQUIRE(*st == 0);
  return s.dir / "fly";
}

// Every vehicle's trajectory.csv byte for byte, and the fleet's separation figures.
inline void check_same_fleet(const fs::path& mission, const fs::path& fly) {
  const json m = summary(mission);
  const json f = summary(fly);
  REQUIRE(m.at("vehicles").size() == f.at("vehicles").size());
  for (const auto& v : f.at("vehicles")) {
    const std::string dir = "vehicle-" + std::to_string(v.at("id").get<int>());
    INFO(dir);
    const std::string a = read_text(mission / dir / "trajectory.csv");
    const std::string b = read_text(fly / dir / "trajectory.csv");
    REQUIRE_FALSE(a.empty());
    CHECK(a.size() == b.size());
    CHECK(a == b);
    // The standoffs it gave way in: the executive's own count offline, its commands' over DDS.
    const auto same = std::find_if(m.at("vehicles").begin(), m.at("vehicles").end(), [&](const json& x) { return x.at("id") == v.at("id"); });
    REQUIRE(same != m.at("vehicles").end());
    CHECK(same->at("give_ways") == v.at("give_ways"));
  }
  for (const char* k : {"reached", "min_separation_m", "separation_violations", "violations", "mission_time_s"}) {
    INFO(k);
    CHECK(m.at(k) == f.at(k));
  }
}


}  // namespace hexnav::test
