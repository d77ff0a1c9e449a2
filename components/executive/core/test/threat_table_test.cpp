// The executive's one threat table (threat_table.hpp) and the run that keeps it across missions
// (executive_run.hpp): plain values, no DDS.
#include "hexnav/executive/executive_run.hpp"
#include "hexnav/executive/threat_table.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace hexnav;
using namespace hexnav::executive;

namespace {

constexpr int kCapacity = 64;  // the DDS service's (its ReplanRequest's bound)

std::vector<std::int32_t> ids(const ThreatTable& t) {
  std::vector<std::int32_t> v;
  for (const KnownPopup& k : t.known()) v.push_back(k.id);
  return v;
}

// 12 x 12 open hex map; key nodes along row 2 then up (as executive_test's).
struct World {
  Map map{Grid(Layout::hex, 12, 12, 1000.0)};
  std::vector<Vec2> path;
  World() {
    const Grid& g = map.grid();
    path = {g.center({2, 1}), g.center({2, 5}), g.center({8, 8})};
  }
  ExecutiveConfig config() const {
    ExecutiveConfig c;
    c.popup_capacity = kCapacity;
    return c;
  }
};

ExecutiveInputs at(double t, Vec2 p) {
  ExecutiveInputs in;
  in.now_s = t;
  in.has_state = true;
  in.state.position_m = p;
  in.state.v_mps = 30.0;
  in.state_stamp_s = t;
  return in;
}

}  // namespace

TEST_CASE("threat table: reports add or move by id, withdrawals remove, the order is the executive's", "[executive][threats]") {
  ThreatTable t(kCapacity);
  CHECK(t.report(0, 4, {100.0, 0.0}, 50.0) == ThreatApplied::added);
  CHECK(t.report(0, 7, {200.0, 0.0}, 60.0) == ThreatApplied::added);
  CHECK(t.report(0, 9, {300.0, 0.0}, 70.0) == ThreatApplied::added);
  CHECK(ids(t) == std::vector<std::int32_t>{4, 7, 9});
  // A known id moves in place.
  int slot = -1;
  CHECK(t.report(0, 7, {250.0, 0.0}, 65.0, &slot) == ThreatApplied::moved);
  CHECK(slot == 1);
  CHECK(ids(t) == std::vector<std::int32_t>{4, 7, 9});
  CHECK(t.known()[1].center_m.x == 250.0);
  CHECK(t.known()[1].radius_m == 65.0);
  // A withdrawal moves the last entry into the freed slot.
  CHECK(t.withdraw(0, 4, &slot) == ThreatApplied::withdrawn);
  CHECK(slot == 0);
  CHECK(ids(t) == std::vector<std::int32_t>{9, 7});
  CHECK(t.withdraw(0, 4) == ThreatApplied::not_known);
  CHECK(t.size() == 2);
  // Values no threat can have are refused.
  CHECK(t.report(0, -1, {0.0, 0.0}, 10.0) == ThreatApplied::invalid);
  CHECK(t.report(0, 1, {std::nan(""), 0.0}, 10.0) == ThreatApplied::invalid);
  CHECK(t.report(0, 1, {0.0, 0.0}, 0.0) == ThreatApplied::invalid);
  CHECK(t.report(0, 1, {0.0, 0.0}, 2e6) == ThreatApplied::invalid);
  CHECK(t.size() == 2);
  t.clear();
  CHECK(t.size() == 0);
}

TEST_CASE("threat table: a new id beyond kMaxThreats is refused, a known one still moves", "[executive][threats]") {
  ThreatTable t(kCapacity);  // no quota: one source may fill it
  for (int i = 0; i < kCapacity; ++i) REQUIRE(t.report(0, i, {i * 10.0, 0.0}, 5.0) == ThreatApplied::added);
  CHECK(t.size() == kCapacity);
  CHECK(t.full());
  CHECK(t.report(0, 1000, {0.0, 0.0}, 5.0) == ThreatApplied::full);
  CHECK(t.size() == kCapacity);
  CHECK(t.report(0, 3, {1.0, 0.0}, 6.0) == ThreatApplied::moved);
  CHECK(t.withdraw(0, 0) == ThreatApplied::withdrawn);
  CHECK(t.report(0, 1000, {0.0, 0.0}, 5.0) == ThreatApplied::added);
}

TEST_CASE("threat table: the same id from two sources is two threats, each withdrawn by its own source only", "[executive][threats]") {
  ThreatTable t(kCapacity);
  CHECK(t.report(1, 0, {100.0, 0.0}, 50.0) == ThreatApplied::added);
  CHECK(t.report(2, 0, {900.0, 0.0}, 80.0) == ThreatApplied::added);
  REQUIRE(t.size() == 2);
  // Keyed by (source, id): no id of its own is made up for either.
  REQUIRE(t.find(2, 0) != nullptr);
  CHECK(t.find(2, 0)->center_m.x == 900.0);
  CHECK(t.find(1, 0)->center_m.x == 100.0);
  CHECK(t.find(3, 0) == nullptr);
  // Source 2 moving its threat 0 moves its own, not source 1's.
  CHECK(t.report(2, 0, {950.0, 0.0}, 80.0) == ThreatApplied::moved);
  CHECK(t.find(1, 0)->center_m.x == 100.0);
  // Source 1 withdrawing its threat 0 leaves source 2's.
  CHECK(t.withdraw(1, 0) == ThreatApplied::withdrawn);
  REQUIRE(t.size() == 1);
  CHECK(t.known()[0].source == 2);
  CHECK(t.known()[0].center_m.x == 950.0);
  CHECK(t.withdraw(1, 0) == ThreatApplied::not_known);
}

TEST_CASE("threat table: one source's new ids beyond its quota are refused, another source's still come in", "[executive][threats][security]") {
  ThreatTable t(kCapacity, 3);
  for (int i = 0; i < 3; ++i) REQUIRE(t.report(2, i, {0.0, 0.0}, 5.0) == ThreatApplied::added);
  CHECK(t.report(2, 3, {0.0, 0.0}, 5.0) == ThreatApplied::source_full);
  CHECK(t.report(2, 1, {0.0, 0.0}, 5.0) == ThreatApplied::moved);  // a known one still moves
  CHECK(t.report(1, 0, {100.0, 0.0}, 50.0) == ThreatApplied::added);
  CHECK(t.count_of(2) == 3);
  CHECK(t.count_of(1) == 1);
}

TEST_CASE("executive threats: two sources' threat 0 are two pop-ups in the field, each withdrawn by its source", "[executive][threats]") {
  World w;
  Executive e(w.map, w.config());
  const Vec2 near = w.path[0] + Vec2{0.0, 400.0};  // within avoid_range_m of the start
  CHECK(e.report_threat(1, 0, near, 100.0) == ThreatApplied::added);
  CHECK(e.report_threat(2, 0, w.path[2], 100.0) == ThreatApplied::added);
  REQUIRE(e.known_popups().size() == 2);
  CHECK(e.known_popups()[0].source == 1);
  CHECK(e.known_popups()[1].source == 2);
  REQUIRE(e.set_path(w.path).ok());
  CHECK(e.step(at(0.0, w.path[0])).mode == Mode::avoiding);
  // Source 2's threat 0 gone: source 1's, the near one, is still in the field.
  CHECK(e.withdraw_threat(2, 0) == ThreatApplied::withdrawn);
  CHECK(e.step(at(0.1, w.path[0])).mode == Mode::avoiding);
  // Source 1's gone too: nothing near.
  CHECK(e.withdraw_threat(1, 0) == ThreatApplied::withdrawn);
  CHECK(e.step(at(0.2, w.path[0])).mode == Mode::following);
  CHECK(e.withdraw_threat(1, 0) == ThreatApplied::not_known);
  CHECK(e.counters().rejected_threats == 0);
}

TEST_CASE("executive run: a threat reported before any mission is the first mission's, in the field and the table", "[executive][threats]") {
  World w;
  ExecutiveRun run(kCapacity);
  CHECK(run.executive() == nullptr);
  CHECK(run.counters().executive.ticks == 0);
  const Vec2 near = w.path[0] + Vec2{0.0, 400.0};
  CHECK(run.report(1, 5, near, 100.0) == ThreatApplied::added);
  CHECK(run.report(2, 5, w.path[2], 300.0) == ThreatApplied::added);  // the same id from another source
  CHECK(run.withdraw(3, 5) == ThreatApplied::not_known);
  REQUIRE(run.threats().size() == 2);
  Executive first(w.map, w.config());
  run.begin(first);
  CHECK(run.executive() == &first);
  // The executive flies with the run's one table: the same entries, not a copy.
  CHECK(first.known_popups().data() == run.threats().known().data());
  REQUIRE(first.known_popups().size() == 2);
  CHECK(first.known_popups()[0].source == 1);
  CHECK(first.known_popups()[1].source == 2);
  CHECK(first.known_popups()[1].id == 5);
  // ... and its field has them: the near one makes it avoid.
  REQUIRE(first.set_path(w.path).ok());
  CHECK(first.step(at(0.0, w.path[0])).mode == Mode::avoiding);
  // Reports during the mission reach table and field through the run.
  CHECK(run.withdraw(1, 5) == ThreatApplied::withdrawn);
  CHECK(run.threats().size() == 1);
  CHECK(first.step(at(0.1, w.path[0])).mode == Mode::following);
}

TEST_CASE("executive run: the next mission is given every threat known, and the counters go on", "[executive][threats]") {
  World w;
  ExecutiveRun run(kCapacity);
  run.set_per_source(2);
  Executive first(w.map, w.config());
  run.begin(first);
  const Vec2 near = w.path[0] + Vec2{0.0, 400.0};
  CHECK(run.report(1, 0, w.path[2], 300.0) == ThreatApplied::added);
  CHECK(run.report(1, 1, near, 100.0) == ThreatApplied::added);
  CHECK(run.report(1, 2, near, 100.0) == ThreatApplied::source_full);  // the run's quota
  CHECK(run.report(2, 0, {std::nan(""), 0.0}, 100.0) == ThreatApplied::invalid);
  CHECK(first.counters().rejected_threats == 2);  // the flying executive counts its refusals
  REQUIRE(first.set_path(w.path).ok());
  CHECK(first.step(at(0.0, w.path[0])).mode == Mode::avoiding);
  CHECK(run.withdraw(1, 0) == ThreatApplied::withdrawn);  // the last moves into its slot
  Executive second(w.map, w.config());
  run.begin(second);
  CHECK(run.executive() == &second);
  REQUIRE(second.known_popups().size() == 1);
  CHECK(second.known_popups()[0].id == 1);
  REQUIRE(second.set_path(w.path).ok());
  CHECK(second.step(at(1.0, w.path[0])).mode == Mode::avoiding);
  // The run's counters: a tick of each executive, and the first's refusals.
  CHECK(run.counters().executive.ticks == 2);
  CHECK(run.counters().executive.rejected_threats == 2);
  CHECK(second.counters().rejected_threats == 0);
  // A report now reaches the second's field, not the first's.
  CHECK(run.withdraw(1, 1) == ThreatApplied::withdrawn);
  CHECK(second.step(at(1.1, w.path[0])).mode == Mode::following);
  CHECK(first.known_popups().empty());  // the one table, seen by both
}
