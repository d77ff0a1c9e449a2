// Packet loss end to end (docs/dds.md#reliability-under-packet-loss): `hexnav mission --loss`
// drops that many per mille of every packet each of the three services sends (Cyclone's
// Internal/Test/XmitLossiness in the built-in loopback config). Lockstep must not lose a tick:
// the trajectory stays hexnav fly's to the byte; real time must stay safe. Domains 131-133.
#include <fstream>

#include "services.hpp"

using namespace hexnav::test;

namespace {

// A short map with one pop-up on the path: the replan's request and answer cross the lossy
// network too (~1000 ticks).
constexpr const char* kShort = R"(name: loss-12
grid:
  layout: hex
  rows: 12
  cols: 12
  spacing_m: 500
  map: |
    ...........G
    ............
    ............
    ....####....
    ............
    ............
    ............
    ....####....
    ............
    ............
    ............
    S...........
start: [0, 0]
goal: [11, 11]
popups:
  - name: popup-1
    center_m: [3000, 0]  # on key node (0, 6) of the plan (the default ICACO, fewest turns): covered, one replan
    radius_m: 350
    appear_s: 20
)";

std::string write_short(const fs::path& dir) {
  const fs::path p = dir / "loss-12.yaml";
  std::ofstream(p) << kShort;
  return p.string();
}

// `hexnav mission SCEN --loss PERMILLE [extra]` to completion; its exit status.
int fly_mission(Services& s, const std::string& scen, int permille, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"mission", scen, "--seed", "1", "--out", (s.dir / "mission").string(), "--domain",
                                std::to_string(s.domain), "--loss", std::to_string(permille), "--keep-logs"};
  args.insert(args.end(), extra.begin(), extra.end());
  Process mission(bin("hexnav"), args, s.dir / "mission.log", dds_env());
  const auto st = mission.wait_exit(300s);
  INFO(s.logs());
  for (const char* f : {"planner.log", "executive.log"}) {
    if (fs::exists(s.dir / "mission" / "logs" / f)) INFO(read_text(s.dir / "mission" / "logs" / f));
  }
  REQUIRE(st.has_value());
  return *st;
}

void check_lockstep_under_loss(int domain, int permille) {
  Services s(domain);
  const std::string scen = write_short(s.dir.path());
  const int st = fly_mission(s, scen, permille);
  INFO(s.logs());
  CHECK(st == 0);
  CHECK_THAT(read_text(s.dir / "mission.log"), Catch::Contains("packets dropped"));
  // On a config of the user's, the loss goes into it (not into the built-in config instead).
  if (other_config()) CHECK_THAT(read_text(s.dir / "mission.log"), Catch::Contains("with Internal/Test/XmitLossiness"));
  const json m = summary(s.dir / "mission");
  CHECK(m.at("replans").get<int>() >= 1);
  const json& d = m.at("dds");
  // Every tick's command came: by lockstep's hand-over (the tick sent again while its answer is
  // overdue), not flown on a timeout.
  CHECK(d.at("step_timeouts") == 0);
  CHECK(d.at("commands") == d.at("ticks"));
  // The loss was real: ticks were sent again.
  CHECK(d.at("resends").get<long>() > 0);
  check_same_flight(s.dir / "mission", s.fly(scen));
}

}  // namespace

TEST_CASE("a lockstep mission under 10 % packet loss gives hexnav fly's trajectory byte for byte", "[dds][mission][loss][plain]") {
  check_lockstep_under_loss(test_domain(131, 211), 100);
}

TEST_CASE("a lockstep mission under 20 % packet loss gives hexnav fly's trajectory byte for byte", "[dds][mission][loss]") {
  check_lockstep_under_loss(132, 200);
}

TEST_CASE("a real-time flight under 10 % packet loss reaches its goal with no violation", "[dds][mission][loss][realtime][plain]") {
  Services s(test_domain(133, 213));
  const std::string scen = write_short(s.dir.path());
  const int st = fly_mission(s, scen, 100, {"--realtime", "--speed", "10"});
  CHECK(st == 0);  // reached with 0 violations
  const json m = summary(s.dir / "mission");
  CHECK(m.at("reached") == true);
  CHECK(m.at("violations") == 0);
  const json& d = m.at("dds");
  CHECK(d.at("mode") == "realtime");
  // The built-in config repairs a lost state within its 0.5 ms heartbeat, before the next one is
  // written: retransmits. Cyclone's default timing (the plain config) heartbeats after 100 ms,
  // when the keep-last-1 writer has long replaced the lost sample: the next state is the repair.
  if (!other_config())
    CHECK(d.at("rexmit_bytes").at("vehicle_state").get<long long>() + d.at("rexmit_bytes").at("sim_clock").get<long long>() > 0);
}
