// One rule for vehicle states (hexnav/executive/state_limits.hpp): the DDS adapter's to_core()
// and the executive core's step() give every state the same verdict, at each bound and just past
// it, and the core counts what it refuses. Before the rule was shared the two disagreed (the
// adapter took v up to 2 v_max and |heading| <= pi, the core v up to 1.5 v_max + 1 and
// |heading| <= 4 pi), so a state one took and the other refused made the vehicle hold without
// ExecutiveStatus counting a rejection.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/executive/state_limits.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::adapter;

namespace {

constexpr double kPi = std::numbers::pi;

struct Probe {
  std::string name;
  double x, y, heading, v, omega;
  bool accepted;  // what the rule says (both must agree with it, and with each other)
};

// What the core makes of one state, given on a fresh executive that has a path.
struct CoreVerdict {
  bool accepted = false;
  std::uint64_t invalid_states = 0;
  const char* field = nullptr;
};

CoreVerdict core_verdict(const Map& map, const ExecutiveConfig& cfg, const std::vector<Vec2>& path, const Probe& p) {
  Executive e(map, cfg);
  REQUIRE(e.set_path(path).ok());
  ExecutiveInputs in;
  in.now_s = 1.0;
  in.has_state = true;
  in.state.position_m = {p.x, p.y};
  in.state.heading_rad = p.heading;
  in.state.v_mps = p.v;
  in.state.omega_radps = p.omega;
  in.state_stamp_s = 1.0;
  const ExecutiveOutput& o = e.step(in);
  CoreVerdict c;
  c.accepted = o.reason != Reason::state_invalid;
  c.invalid_states = e.counters().invalid_states;
  c.field = e.last_state_fault().field;
  return c;
}

}  // namespace

TEST_CASE("the adapter and the core give a vehicle state at each bound the same verdict, and the core counts a refusal",
          "[executive][adapter][state_limits]") {
  // Non-default limits, so a rule that ignores the mission's config fails.
  ExecutiveConfig cfg;
  cfg.limits.v_max_mps = 40.0;
  cfg.limits.omega_max_radps = deg_to_rad(25.0);
  REQUIRE(cfg.validate().ok());
  const Map map(Grid(Layout::hex, 12, 12, 1000.0));
  const Grid& g = map.grid();
  const std::vector<Vec2> path{g.center({2, 1}), g.center({2, 5}), g.center({8, 8})};
  const StateLimits lim = StateLimits::from(cfg, g);
  const Vec2 lo = g.min_corner_m();
  const Vec2 hi = g.max_corner_m();
  const double vmax = cfg.limits.v_max_mps;
  const double wmax = cfg.limits.omega_max_radps;
  const double m = StateLimits::kOutsideMargin_m;
  const Vec2 c = g.center({5, 5});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double tiny = 1e-9;
  const std::vector<Probe> probes{
      {"nominal", c.x, c.y, 0.5, 30.0, 0.1, true},
      {"v = 0", c.x, c.y, 0.5, 0.0, 0.0, true},
      {"v just below 0", c.x, c.y, 0.5, -tiny, 0.0, false},
      {"v = 2 v_max", c.x, c.y, 0.5, 2 * vmax, 0.0, true},
      {"v just above 2 v_max", c.x, c.y, 0.5, 2 * vmax + tiny, 0.0, false},
      // Where the two used to disagree: above the core's old 1.5 v_max + 1.
      {"v = 1.9 v_max", c.x, c.y, 0.5, 1.9 * vmax, 0.0, true},
      {"omega = 2 omega_max", c.x, c.y, 0.5, 30.0, 2 * wmax, true},
      {"omega = -2 omega_max", c.x, c.y, 0.5, 30.0, -2 * wmax, true},
      {"omega beyond 2 omega_max", c.x, c.y, 0.5, 30.0, 2 * wmax * (1 + 1e-9), false},
      {"omega beyond -2 omega_max", c.x, c.y, 0.5, 30.0, -2 * wmax * (1 + 1e-9), false},
      {"heading = pi", c.x, c.y, kPi, 30.0, 0.0, true},
      {"heading = -pi", c.x, c.y, -kPi, 30.0, 0.0, true},
      {"heading = pi + slack", c.x, c.y, kPi + 0.9e-6, 30.0, 0.0, true},
      {"heading beyond pi + slack", c.x, c.y, kPi + 1.1e-6, 30.0, 0.0, false},
      // Where the two used to disagree: unwrapped headings the core took up to 4 pi.
      {"heading = 2 pi (unwrapped)", c.x, c.y, 2 * kPi, 30.0, 0.0, false},
      {"heading = -3 pi", c.x, c.y, -3 * kPi, 30.0, 0.0, false},
      {"x = west edge - 10 km", lo.x - m, c.y, 0.5, 30.0, 0.0, true},
      {"x beyond west edge - 10 km", lo.x - m - 1e-3, c.y, 0.5, 30.0, 0.0, false},
      {"x = east edge + 10 km", hi.x + m, c.y, 0.5, 30.0, 0.0, true},
      {"x beyond east edge + 10 km", hi.x + m + 1e-3, c.y, 0.5, 30.0, 0.0, false},
      {"y = south edge - 10 km", c.x, lo.y - m, 0.5, 30.0, 0.0, true},
      {"y beyond south edge - 10 km", c.x, lo.y - m - 1e-3, 0.5, 30.0, 0.0, false},
      {"y = north edge + 10 km", c.x, hi.y + m, 0.5, 30.0, 0.0, true},
      {"y beyond north edge + 10 km", c.x, hi.y + m + 1e-3, 0.5, 30.0, 0.0, false},
      {"NaN x", nan, c.y, 0.5, 30.0, 0.0, false},
      {"inf y", c.x, -inf, 0.5, 30.0, 0.0, false},
      {"NaN heading", c.x, c.y, nan, 30.0, 0.0, false},
      {"inf v", c.x, c.y, 0.5, inf, 0.0, false},
      {"NaN omega", c.x, c.y, 0.5, 30.0, nan, false},
  };
  for (const Probe& p : probes) {
    INFO(p.name);
    hexnav_msg_VehicleState msg{};
    msg.vehicle_id = 1;
    msg.seq = 5;
    msg.x_m = p.x;
    msg.y_m = p.y;
    msg.heading_rad = p.heading;
    msg.v_mps = p.v;
    msg.omega_radps = p.omega;
    VehicleState out;
    const StateResult adapter = to_core(msg, 1, 0, lim, out);
    const CoreVerdict core = core_verdict(map, cfg, path, p);
    CHECK((adapter.verdict == Verdict::accepted) == p.accepted);
    CHECK(core.accepted == p.accepted);
    // A refusal is counted, an acceptance is not.
    CHECK(core.invalid_states == (p.accepted ? 0U : 1U));
    if (!p.accepted) {
      // Both name the same field.
      REQUIRE(adapter.why.field != nullptr);
      REQUIRE(core.field != nullptr);
      CHECK(std::string(adapter.why.field) == core.field);
    }
  }
}

TEST_CASE("check_state names what is wrong and takes the map from the mission", "[executive][state_limits]") {
  const Grid g(Layout::hex, 4, 4, 500.0);
  const StateLimits lim = StateLimits::from(VehicleLimits{}, g);
  CHECK(lim.area_min_m == g.min_corner_m());
  CHECK(lim.area_max_m == g.max_corner_m());
  VehicleState s;
  s.position_m = g.center({1, 1});
  CHECK_FALSE(check_state(s, lim));
  s.v_mps = 101.0;
  const StateFault f = check_state(s, lim);
  REQUIRE(f);
  CHECK(std::string(f.field) == "v_mps");
  CHECK(std::string(f.what) == "must be in [0, 2 v_max_mps]");
  CHECK(f.value == 101.0);
  // Before a mission (no map): any finite position.
  s.v_mps = 10.0;
  s.position_m = {1e12, -1e12};
  CHECK_FALSE(check_state(s, StateLimits{}));
  CHECK(check_state(s, lim));
}
