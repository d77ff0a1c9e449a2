// The executive adapter's conversions (conversions.cpp): sample validation and conversion,
// command/status filling; every wire field's accept/reject case is its own check. No DDS traffic.
// The lock-free hand-offs and FixedText are in lockfree_test.cpp.
#include <catch2/catch.hpp>

#include <cstring>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/wire/modes.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::adapter;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

hexnav_msg_VehicleState good_state() {
  hexnav_msg_VehicleState m{};
  m.vehicle_id = 1;
  m.seq = 10;
  m.stamp_ns = 5'000'000'000;
  m.x_m = 1500.0;
  m.y_m = 2500.0;
  m.heading_rad = 0.5;
  m.v_mps = 30.0;
  m.omega_radps = 0.1;
  return m;
}

StateLimits map_limits() {
  const Grid g(Layout::hex, 12, 12, 1000.0);
  return StateLimits::from(ExecutiveConfig{}, g);
}

std::string why_text(const hexnav_msg_VehicleState& m, const BadField& r) {
  ErrorText t;
  describe_rejection(t, m, r);
  return std::string(t.view());
}

// An enum value no IDL enumerator has, as a faulty or newer writer could send.
hexnav_msg_PlanStatus wire_status(std::int32_t v) {
  hexnav_msg_PlanStatus s;
  static_assert(sizeof s == sizeof v);
  std::memcpy(&s, &v, sizeof s);
  return s;
}

dds_sample_info_t alive_info() {
  dds_sample_info_t i{};
  i.valid_data = true;
  i.instance_state = DDS_IST_ALIVE;
  return i;
}

}  // namespace

TEST_CASE("a valid vehicle state converts field by field", "[executive][adapter]") {
  VehicleState out;
  const auto r = to_core(good_state(), 1, 9, map_limits(), out);
  REQUIRE(r.verdict == Verdict::accepted);
  CHECK(out.position_m == Vec2{1500.0, 2500.0});
  CHECK(out.heading_rad == 0.5);
  CHECK(out.v_mps == 30.0);
  CHECK(out.omega_radps == 0.1);
}

TEST_CASE("another vehicle's state is ignored, not rejected", "[executive][adapter]") {
  auto m = good_state();
  m.vehicle_id = 2;
  m.x_m = kNaN;
  VehicleState out;
  CHECK(to_core(m, 1, 0, map_limits(), out).verdict == Verdict::ignored);
}

TEST_CASE("vehicle states with NaN, inf or out-of-range fields are rejected naming the field", "[executive][adapter]") {
  const StateLimits lim = map_limits();
  const double vmax = lim.v_max_mps;
  const double wmax = lim.omega_max_radps;
  struct Case {
    const char* name;
    void (*mutate)(hexnav_msg_VehicleState&, double vmax, double wmax);
    const char* field;
  };
  const Case cases[] = {
      {"NaN x", [](hexnav_msg_VehicleState& m, double, double) { m.x_m = kNaN; }, "x_m"},
      {"inf y", [](hexnav_msg_VehicleState& m, double, double) { m.y_m = -kInf; }, "y_m"},
      {"NaN heading", [](hexnav_msg_VehicleState& m, double, double) { m.heading_rad = kNaN; }, "heading_rad"},
      {"inf v", [](hexnav_msg_VehicleState& m, double, double) { m.v_mps = kInf; }, "v_mps"},
      {"NaN omega", [](hexnav_msg_VehicleState& m, double, double) { m.omega_radps = kNaN; }, "omega_radps"},
      {"v < 0", [](hexnav_msg_VehicleState& m, double, double) { m.v_mps = -0.001; }, "v_mps"},
      {"v > 2 v_max", [](hexnav_msg_VehicleState& m, double v, double) { m.v_mps = 2 * v + 1e-9; }, "v_mps"},
      {"omega > 2 omega_max", [](hexnav_msg_VehicleState& m, double, double w) { m.omega_radps = 2 * w * 1.0001; }, "omega_radps"},
      {"omega < -2 omega_max", [](hexnav_msg_VehicleState& m, double, double w) { m.omega_radps = -2 * w * 1.0001; }, "omega_radps"},
      {"heading > pi", [](hexnav_msg_VehicleState& m, double, double) { m.heading_rad = std::numbers::pi + 2e-6; }, "heading_rad"},
      {"heading < -pi", [](hexnav_msg_VehicleState& m, double, double) { m.heading_rad = -4.0; }, "heading_rad"},
      {"10 km west of the map", [](hexnav_msg_VehicleState& m, double, double) { m.x_m = -500.0 - 10'000.0 - 1.0; }, "x_m"},
      {"far north", [](hexnav_msg_VehicleState& m, double, double) { m.y_m = 1e9; }, "y_m"},
      {"duplicate seq", [](hexnav_msg_VehicleState& m, double, double) { m.seq = 9; }, "seq"},
      {"old seq", [](hexnav_msg_VehicleState& m, double, double) { m.seq = 1; }, "seq"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    auto m = good_state();
    c.mutate(m, vmax, wmax);
    VehicleState out;
    out.v_mps = 123.0;
    const auto r = to_core(m, 1, 9, lim, out);
    CHECK(r.verdict == Verdict::rejected);
    CHECK(std::string(r.why.field) == c.field);
    CHECK(out.v_mps == 123.0);  // untouched
    const std::string text = why_text(m, r.why);
    CHECK_THAT(text, Catch::StartsWith("vehicle_state(vehicle 1, seq "));
    CHECK_THAT(text, Catch::Contains(std::string(").") + c.field + ": "));
  }
}

TEST_CASE("vehicle state limits are inclusive at their bounds", "[executive][adapter]") {
  const StateLimits lim = map_limits();
  VehicleState out;
  auto m = good_state();
  m.v_mps = 0.0;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  m.v_mps = 2 * lim.v_max_mps;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  m.omega_radps = -2 * lim.omega_max_radps;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  m.heading_rad = std::numbers::pi + 0.9e-6;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  m.heading_rad = -std::numbers::pi;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  // Outside the map (a violation the executive must fly out of) but within 10 km of it.
  m.x_m = lim.area_min_m.x - 10'000.0;
  m.y_m = lim.area_max_m.y + 9'999.0;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  m.seq = 10;
  CHECK(to_core(m, 1, 9, lim, out).verdict == Verdict::accepted);
  // Before a mission there is no map: any position within the speed/rate limits.
  m.x_m = 1e12;
  CHECK(to_core(m, 1, 9, StateLimits{}, out).verdict == Verdict::accepted);
}

TEST_CASE("rejection texts show the value that was wrong", "[executive][adapter]") {
  auto m = good_state();
  m.seq = 7;
  m.v_mps = -5.0;
  VehicleState out;
  const auto r = to_core(m, 1, 0, map_limits(), out);
  CHECK(why_text(m, r.why) == "vehicle_state(vehicle 1, seq 7).v_mps: must be in [0, 2 v_max_mps] (got -5)");
  m.v_mps = 1.0;
  m.heading_rad = kNaN;
  CHECK(why_text(m, to_core(m, 1, 0, map_limits(), out).why) == "vehicle_state(vehicle 1, seq 7).heading_rad: not finite (got nan)");
}

TEST_CASE("mission time on the tick grid is exactly hexnav fly's k * dt", "[executive][adapter]") {
  for (std::int64_t k : {0LL, 1LL, 3LL, 7LL, 150LL, 999LL, 1003LL, 11468LL, 123456LL, 9'999'999LL}) {
    INFO(k);
    CHECK(mission_time_s(k * 100'000'000, 100'000'000, 0.1) == static_cast<double>(k) * 0.1);
  }
  // Off the grid: whole periods plus the rest in ns.
  CHECK(mission_time_s(250'000'000, 100'000'000, 0.1) == Approx(0.25).margin(1e-15));
  CHECK(mission_time_s(-100'000'000, 100'000'000, 0.1) == -0.1);
  CHECK(mission_time_s(1'500'000'000, 0, 0.1) == Approx(1.5));
  CHECK(to_ns(0.3) == 300'000'000);
  CHECK(to_ns(kNaN) == 0);
  // Plain ns * 1e-9 would not be k * dt: the reason for the grid.
  int differ = 0;
  for (std::int64_t k = 0; k < 20000; ++k) differ += static_cast<double>(k * 100'000'000) * 1e-9 != static_cast<double>(k) * 0.1;
  CHECK(differ > 0);
}

namespace {
struct PathMsg {
  hexnav_msg_GlobalPath m{};
  std::vector<hexnav_msg_Point2> pts;
  PathMsg(std::uint64_t mission, std::uint32_t plan, std::vector<hexnav_msg_Point2> p,
          hexnav_msg_PlanStatus status = hexnav_msg_PLAN_OK)
      : pts(std::move(p)) {
    m.vehicle_id = 1;
    m.mission_id = mission;
    m.plan_id = plan;
    m.status = status;
    m.key_nodes_m._buffer = pts.data();
    m.key_nodes_m._length = m.key_nodes_m._maximum = static_cast<std::uint32_t>(pts.size());
  }
};
PathContext ctx(std::uint64_t mission, std::uint32_t last_plan, std::uint32_t outstanding = 0) {
  PathContext c;
  c.vehicle_id = 1;
  c.mission_id = mission;
  c.last_plan_id = last_plan;
  c.outstanding_request_id = outstanding;
  return c;
}
}  // namespace

TEST_CASE("a global path is flown, ignored, kept for its mission or rejected", "[executive][adapter]") {
  const std::vector<hexnav_msg_Point2> nodes{{0, 0}, {1000, 0}, {1000, 2000}};
  PathMsg p(7, 1, nodes);
  CHECK(check_path(p.m, ctx(7, 0)).action == PathAction::fly);
  std::vector<Vec2> buf(10);
  const auto span = key_nodes(p.m, buf);
  REQUIRE(span.size() == 3);
  CHECK(span[2] == Vec2{1000, 2000});

  CHECK(check_path(p.m, ctx(7, 1)).action == PathAction::ignored);   // the same plan again
  CHECK(check_path(p.m, ctx(7, 2)).action == PathAction::ignored);   // older than the one flown
  CHECK(check_path(p.m, ctx(8, 0)).action == PathAction::other_mission);
  CHECK(check_path(p.m, ctx(0, 0)).action == PathAction::other_mission);  // no mission yet
  p.m.vehicle_id = 2;
  CHECK(check_path(p.m, ctx(7, 0)).action == PathAction::ignored);

  PathMsg nan(7, 2, {{0, 0}, {kNaN, 5}, {1, 1}});
  auto r = check_path(nan.m, ctx(7, 1));
  CHECK(r.action == PathAction::rejected);
  CHECK(std::string(r.why.field) == "key_nodes_m");
  CHECK(r.why.index == 1);
  ErrorText t;
  describe_rejection(t, nan.m, r.why);
  CHECK(std::string(t.view()) == "global_path(vehicle 1, mission 7, plan 2).key_nodes_m[1]: not finite (got nan)");
  PathMsg inf_y(7, 2, {{0, kInf}});
  CHECK(check_path(inf_y.m, ctx(7, 1)).why.index == 0);

  PathMsg empty(7, 2, {});
  CHECK(check_path(empty.m, ctx(7, 1)).action == PathAction::rejected);
  std::vector<hexnav_msg_Point2> many(4097, {1, 1});
  PathMsg too_long(7, 2, many);
  CHECK(check_path(too_long.m, ctx(7, 1)).action == PathAction::rejected);
  std::vector<hexnav_msg_Point2> most(4096, {1, 1});
  PathMsg longest(7, 2, most);
  CHECK(check_path(longest.m, ctx(7, 1)).action == PathAction::fly);

  // The certificate: -1 (none) or finite and >= 0; NaN, inf and other negatives are rejected by name.
  PathMsg certified(7, 2, nodes);
  certified.m.optimum_cost = 41.5;
  certified.m.gap_pct = 2.25;
  certified.m.deadline_hit = true;
  CHECK(check_path(certified.m, ctx(7, 1)).action == PathAction::fly);
  certified.m.optimum_cost = certified.m.gap_pct = -1.0;  // CACO: no certificate
  CHECK(check_path(certified.m, ctx(7, 1)).action == PathAction::fly);
  certified.m.gap_pct = kNaN;
  r = check_path(certified.m, ctx(7, 1));
  CHECK(r.action == PathAction::rejected);
  describe_rejection(t, certified.m, r.why);
  CHECK(std::string(t.view()) == "global_path(vehicle 1, mission 7, plan 2).gap_pct: must be -1 (no certificate) or finite and >= 0 (got nan)");
  for (double bad : {-0.5, -2.0, kInf}) {
    certified.m.gap_pct = bad;
    CHECK(std::string(check_path(certified.m, ctx(7, 1)).why.field) == "gap_pct");
  }
  certified.m.gap_pct = 0.0;
  for (double bad : {kNaN, -3.0, kInf}) {
    certified.m.optimum_cost = bad;
    r = check_path(certified.m, ctx(7, 1));
    CHECK(r.action == PathAction::rejected);
    CHECK(std::string(r.why.field) == "optimum_cost");
  }

  PathMsg bad_status(7, 2, nodes, wire_status(17));
  r = check_path(bad_status.m, ctx(7, 1));
  CHECK(r.action == PathAction::rejected);
  CHECK(std::string(r.why.field) == "status");
}

TEST_CASE("PLAN_NO_PATH / PLAN_REJECTED make the executive hold only for the replan it awaits", "[executive][adapter]") {
  for (auto status : {hexnav_msg_PLAN_NO_PATH, hexnav_msg_PLAN_REJECTED}) {
    PathMsg answer(7, 3, {}, status);
    CHECK(check_path(answer.m, ctx(7, 2, 2)).action == PathAction::unavailable);  // answers request 2
    CHECK(check_path(answer.m, ctx(7, 2, 0)).action == PathAction::ignored);      // nothing awaited
    CHECK(check_path(answer.m, ctx(7, 2, 3)).action == PathAction::ignored);      // answers another request
    PathMsg initial(7, 1, {}, status);
    CHECK(check_path(initial.m, ctx(7, 0)).action == PathAction::no_plan);
  }
}

TEST_CASE("threat reports: live ones reported, disposed ones withdrawn, orphaned ones kept, bad ones rejected", "[executive][adapter]") {
  hexnav_msg_ThreatReport t{};
  t.source_id = 2;
  t.threat_id = 3;
  t.center_m = {100, 200};
  t.radius_m = 500;
  CHECK(check_threat(t, alive_info()).action == ThreatAction::report);
  t.radius_m = 1e6;  // implausible by default (ThreatLimits::max_radius_m), taken with a limit that allows it
  CHECK(check_threat(t, alive_info()).action == ThreatAction::rejected);
  ThreatLimits wide;
  wide.max_radius_m = 1e6;
  CHECK(check_threat(t, alive_info(), wide).action == ThreatAction::report);

  dds_sample_info_t gone = alive_info();
  gone.instance_state = DDS_IST_NOT_ALIVE_DISPOSED;
  gone.valid_data = false;
  CHECK(check_threat(t, gone).action == ThreatAction::withdraw);
  gone.valid_data = true;  // the disposal rode on a sample not yet taken
  t.radius_m = kNaN;       // whatever it says
  CHECK(check_threat(t, gone).action == ThreatAction::withdraw);
  // Its writer died: nobody said the threat is gone, so it is kept (and a sample that came
  // with the notice is still a report).
  dds_sample_info_t orphan = alive_info();
  orphan.instance_state = DDS_IST_NOT_ALIVE_NO_WRITERS;
  orphan.valid_data = false;
  CHECK(check_threat(t, orphan).action == ThreatAction::keep);
  orphan.valid_data = true;
  t.radius_m = 500;
  CHECK(check_threat(t, orphan).action == ThreatAction::report);

  struct Case {
    double x, y, r;
    std::int32_t id;
    const char* field;
  };
  for (const Case& c : {Case{0, 0, kNaN, 1, "radius_m"}, Case{0, 0, 0.0, 1, "radius_m"}, Case{0, 0, -3, 1, "radius_m"},
                        Case{0, 0, 1e6 + 1, 1, "radius_m"}, Case{kInf, 0, 10, 1, "center_m.x_m"},
                        Case{0, kNaN, 10, 1, "center_m.y_m"}, Case{0, 0, 10, -1, "threat_id"},
                        Case{2e6, 0, 10, 1, "center_m.x_m"}, Case{0, -2e6, 10, 1, "center_m.y_m"}, Case{0, 0, 10001, 1, "radius_m"}}) {
    INFO(c.field << " " << c.r);
    t.threat_id = c.id;
    t.center_m = {c.x, c.y};
    t.radius_m = c.r;
    const auto r = check_threat(t, alive_info());
    CHECK(r.action == ThreatAction::rejected);
    CHECK(std::string(r.why.field) == c.field);
  }
  // No source: the key would collide with every other source's.
  t.source_id = 0;
  t.threat_id = 1;
  t.center_m = {0, 0};
  t.radius_m = 10;
  CHECK(check_threat(t, alive_info()).action == ThreatAction::rejected);
  CHECK(std::string(check_threat(t, alive_info()).why.field) == "source_id");
  t.source_id = 2;
  t.threat_id = 4;
  t.center_m = {0, 0};
  t.radius_m = kNaN;
  ErrorText text;
  describe_rejection(text, t, check_threat(t, alive_info()).why);
  CHECK(std::string(text.view()) == "threat_report(source 2, threat 4).radius_m: must be finite and > 0 m (got nan)");
}

TEST_CASE("command, replan request and status are filled from the executive's output", "[executive][adapter]") {
  ExecutiveOutput out;
  out.command = {12.5, -0.1};
  out.mode = Mode::avoiding;
  out.subpath = 3;
  out.idwa_ran = true;
  out.idwa.fallback = true;
  CommandContext cc;
  cc.vehicle_id = 4;
  cc.stamp_ns = 42;
  cc.seq = 9;
  cc.state_seq = 8;
  cc.tick = 7;
  cc.plan_id = 2;
  cc.replan_request_id = 1;
  cc.cycle_us = 55.0F;
  hexnav_msg_VelocityCommand c{};
  fill_command(c, out, cc);
  CHECK(c.vehicle_id == 4);
  CHECK(c.stamp_ns == 42);
  CHECK(c.seq == 9);
  CHECK(c.state_seq == 8);
  CHECK(c.tick == 7);
  CHECK(c.v_mps == 12.5);
  CHECK(c.omega_radps == -0.1);
  CHECK(c.mode == hexnav_msg_MODE_AVOIDING);
  CHECK(c.subpath == 3);
  CHECK(c.plan_id == 2);
  CHECK(c.replan_request_id == 1);
  CHECK(c.fallback);
  CHECK(c.cycle_us == 55.0F);

  std::vector<KnownPopup> known;
  for (int i = 0; i < 70; ++i) known.push_back({i, {1.0 * i, 2.0}, 300.0});
  std::vector<hexnav_msg_Disk> disks(kMaxThreats);
  hexnav_msg_ReplanRequest r{};
  r.avoid._buffer = disks.data();
  r.avoid._maximum = kMaxThreats;
  ReplanRequest req;
  req.id = 3;
  req.reason = Reason::subpath_blocked;
  req.from_m = {10, 20};
  req.time_s = 12.3;
  fill_replan_request(r, 1, 5, req, known, 100.0);
  CHECK(r.request_id == 3);
  CHECK(r.mission_id == 5);
  CHECK(r.reason == hexnav_msg_REPLAN_SUBPATH_BLOCKED);
  CHECK(r.from_m.x_m == 10);
  CHECK(r.stamp_ns == 12'300'000'000);
  CHECK(r.avoid._length == 64);  // the IDL bound
  CHECK(r.avoid._buffer[63].threat_id == 63);
  CHECK(r.inflation_m == 100.0);

  hexnav_msg_ExecutiveStatus s{};
  StatusContext sc;
  sc.vehicle_id = 1;
  sc.mission_id = 0;
  std::string long_error(400, 'e');
  sc.last_error = long_error.c_str();
  sc.counters.rejected_states = 5;
  fill_status(s, sc);
  CHECK(s.mode == hexnav_msg_MODE_IDLE);
  CHECK(s.rejected_states == 5);
  CHECK(std::string(s.last_error).size() == 255);  // truncated into string<255>
}
