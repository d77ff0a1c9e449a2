// Proves that the executive's steady-state cycle (and IDWA on its own) makes no heap
// allocation: tests/support/alloc_counter.hpp counts every operator new and malloc.
#include <catch2/catch.hpp>
#include <vector>

#include "alloc_counter.hpp"
#include "hexnav/executive/executive.hpp"

using namespace hexnav;
using namespace hexnav::executive;

namespace {

Map cluttered() {
  Map m(Grid(Layout::hex, 30, 30, 1000.0));
  for (int r = 3; r < 27; r += 4) {
    for (int c = 2; c < 28; c += 3) m.set_obstacle({r, c});
  }
  return m;
}

}  // namespace

TEST_CASE("A steady-state executive cycle makes no heap allocation", "[executive][alloc]") {
  const Map map = cluttered();
  ExecutiveConfig cfg;
  Executive e(map, cfg);
  const Grid& g = map.grid();
  const std::vector<Vec2> path{g.center({1, 1}), g.center({1, 20}), g.center({25, 20})};
  REQUIRE(e.set_path(path).ok());
  // Ten pop-ups; the first two sit beside the first leg, close enough to steer around.
  REQUIRE(e.report_popup(0, g.center({1, 8}) + Vec2{0, 650}, 400.0));
  REQUIRE(e.report_popup(1, g.center({1, 14}) + Vec2{0, -600}, 350.0));
  for (int i = 2; i < 10; ++i) REQUIRE(e.report_popup(i, g.center({5 + 2 * i, 12}) + Vec2{300, 0}, 600.0));
  VehicleModel vehicle(cfg.limits, {g.center({1, 1}), 0.0, 0.0, 0.0});
  double t = 0.0;
  ExecutiveInputs in;
  in.has_state = true;
  // Warm up (first calls may touch lazily built state), then count.
  for (int k = 0; k < 50; ++k, t += 0.1) {
    in.now_s = t;
    in.state = vehicle.state();
    in.state_stamp_s = t;
    vehicle.step(e.step(in).command, 0.1);
  }
  long queries = 0;
  int avoiding = 0;
  const auto allocations = hexnav::test::count_allocations([&] {
    for (int k = 0; k < 3000; ++k, t += 0.1) {
      in.now_s = t;
      in.state = vehicle.state();
      in.state_stamp_s = t;
      const ExecutiveOutput& o = e.step(in);
      queries += o.idwa.queries;
      if (o.mode == Mode::avoiding) ++avoiding;
      if (o.mode == Mode::arrived) break;
      vehicle.step(o.command, 0.1);
    }
  });
  CHECK(allocations.news == 0);
  CHECK(allocations.mallocs == 0);
  // The loop did real work: FCL queries near obstacles and pop-ups.
  CHECK(queries > 1000);
  CHECK(avoiding > 0);
}

TEST_CASE("An IDWA cycle makes no heap allocation in either clearance mode", "[idwa][alloc]") {
  const Map map = cluttered();
  ThreatField field(map, 16);
  field.set_popup(0, {9000, 9000}, 700.0);
  for (ClearanceMode mode : {ClearanceMode::swept, ClearanceMode::per_point}) {
    IdwaConfig cfg;
    cfg.clearance_mode = mode;
    Idwa idwa(cfg, VehicleLimits{});
    VehicleState s{{7000, 8200}, 0.5, 40.0, 0.0};
    idwa.step(s, {12000, 12000}, field);
    int queries = 0;
    const auto allocations = hexnav::test::count_allocations([&] {
      for (int k = 0; k < 200; ++k) {
        const IdwaDecision& d = idwa.step(s, {12000, 12000}, field);
        queries += d.stats.queries;
        s = integrate_arc(s, d.command.v_mps, d.command.omega_radps, 0.1);
      }
    });
    CHECK(allocations.news == 0);
    CHECK(allocations.mallocs == 0);
    CHECK(queries > 200);
  }
}

TEST_CASE("An executive cycle with 31 other vehicles makes no heap allocation", "[executive][fleet][alloc]") {
  const Map map = cluttered();
  ExecutiveConfig cfg;
  Executive e(map, cfg);
  e.set_fleet(1, 150.0);
  const Grid& g = map.grid();
  const std::vector<Vec2> path{g.center({1, 1}), g.center({1, 20}), g.center({25, 20})};
  REQUIRE(e.set_path(path).ok());
  VehicleModel vehicle(cfg.limits, {g.center({1, 1}), 0.0, 0.0, 0.0});
  // 31 others plus one beyond the capacity (dropped) and the vehicle itself.
  std::vector<OtherVehicle> sky;
  for (int i = 0; i < 33; ++i) {
    VehicleState s;
    // Along the first leg, just beside it, coming head-on.
    s.position_m = g.center({1, 1}) + Vec2{1500.0 + 150.0 * i, i % 2 == 0 ? 60.0 : -60.0};
    s.heading_rad = 3.1;
    s.v_mps = 40.0;
    sky.push_back({i + 2, s, 0.0});
  }
  double t = 0.0;
  ExecutiveInputs in;
  in.has_state = true;
  in.others = sky;
  int separation_rejections = 0;  // candidates the disks ruled out (separation, or braking short of them)
  const auto allocations = hexnav::test::count_allocations([&] {
    for (int k = 0; k < 300; ++k, t += 0.1) {
      in.now_s = t;
      in.state = vehicle.state();
      in.state_stamp_s = t;
      for (OtherVehicle& o : sky) o.stamp_s = t;
      const ExecutiveOutput& o = e.step(in);
      separation_rejections += o.idwa.rejected_separation + o.idwa.rejected_braking;
      vehicle.step(o.command, 0.1);
    }
  });
  CHECK(allocations.news == 0);
  CHECK(allocations.mallocs == 0);
  CHECK(e.idwa().moving_disks().size() == 31);
  CHECK(separation_rejections > 0);
}

// The error style of the loop (common/result.hpp: a StaticError holds a static message): a
// refused path or command, and an accepted one, allocate nothing either.
TEST_CASE("Refused and accepted paths and commands make no heap allocation", "[executive][alloc]") {
  const Map map = cluttered();
  ExecutiveConfig cfg;
  Executive e(map, cfg);
  const Grid& g = map.grid();
  const std::vector<Vec2> path{g.center({1, 1}), g.center({1, 20}), g.center({25, 20})};
  const std::vector<Vec2> empty;
  const std::vector<Vec2> too_long(static_cast<std::size_t>(cfg.max_key_nodes) + 1, g.center({1, 1}));
  int refused = 0;
  int accepted = 0;
  const auto allocations = hexnav::test::count_allocations([&] {
    refused += e.command(FlightCommandKind::new_goal, g.center({25, 20})).ok() ? 0 : 1;  // no path yet
    refused += e.set_path(empty).ok() ? 0 : 1;
    const Result<void, StaticError> long_path = e.set_path(too_long);
    refused += long_path.ok() ? 0 : 1;
    if (!long_path.ok() && long_path.error().kind == ErrorKind::out_of_range) ++refused;
    accepted += e.set_path(path).ok() ? 1 : 0;
    refused += e.command(FlightCommandKind::new_goal, {-1e9, 0.0}).ok() ? 0 : 1;  // off the map
    accepted += e.command(FlightCommandKind::hold).ok() ? 1 : 0;
    accepted += e.command(FlightCommandKind::abort).ok() ? 1 : 0;
    refused += e.command(FlightCommandKind::resume).ok() ? 0 : 1;  // the flight has ended
  });
  CHECK(allocations.news == 0);
  CHECK(allocations.mallocs == 0);
  CHECK(refused == 6);
  CHECK(accepted == 3);
  CHECK(e.counters().rejected_paths == 2);
  CHECK(e.counters().commands_rejected == 3);
}
