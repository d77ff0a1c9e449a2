// The service's threat table and batch (threat_table.hpp): plain values, no domain.
#include <catch2/catch.hpp>

#include <vector>

#include "hexnav/executive/adapter/threat_table.hpp"

using namespace hexnav;
using namespace hexnav::executive::adapter;

namespace {

ThreatChange report(std::int32_t id, double x, double r, std::uint64_t gen = 0) {
  ThreatChange c;
  c.id = id;
  c.center_m = {x, 0.0};
  c.radius_m = r;
  c.generation = gen;
  return c;
}
ThreatChange withdrawal(std::int32_t id) {
  ThreatChange c;
  c.withdraw = true;
  c.id = id;
  c.generation = ~0ULL;
  return c;
}
std::vector<std::int32_t> ids(const ThreatTable& t) {
  std::vector<std::int32_t> v;
  for (const KnownThreat& k : t.known()) v.push_back(k.id);
  return v;
}

}  // namespace

TEST_CASE("threat table: reports add or move by id, withdrawals remove, the order is the executive's", "[executive][threats]") {
  ThreatTable t;
  CHECK(t.apply(report(4, 100.0, 50.0)) == ThreatApplied::added);
  CHECK(t.apply(report(7, 200.0, 60.0)) == ThreatApplied::added);
  CHECK(t.apply(report(9, 300.0, 70.0)) == ThreatApplied::added);
  CHECK(ids(t) == std::vector<std::int32_t>{4, 7, 9});
  // A known id moves in place.
  CHECK(t.apply(report(7, 250.0, 65.0)) == ThreatApplied::moved);
  CHECK(ids(t) == std::vector<std::int32_t>{4, 7, 9});
  CHECK(t.known()[1].center_m.x == 250.0);
  CHECK(t.known()[1].radius_m == 65.0);
  // A withdrawal moves the last entry into the freed slot.
  CHECK(t.apply(withdrawal(4)) == ThreatApplied::withdrawn);
  CHECK(ids(t) == std::vector<std::int32_t>{9, 7});
  CHECK(t.apply(withdrawal(4)) == ThreatApplied::not_known);
  CHECK(t.size() == 2);
  t.clear();
  CHECK(t.size() == 0);
}

TEST_CASE("threat table: a new id beyond kMaxThreats is refused, a known one still moves", "[executive][threats]") {
  ThreatTable t;
  t.set_per_source(kMaxThreats + 1);  // one source may fill it (16 by default: ThreatLimits; a source at its quota is source_full first)
  for (int i = 0; i < kMaxThreats; ++i) REQUIRE(t.apply(report(i, i * 10.0, 5.0)) == ThreatApplied::added);
  CHECK(t.size() == kMaxThreats);
  CHECK(t.apply(report(1000, 0.0, 5.0)) == ThreatApplied::full);
  CHECK(t.size() == kMaxThreats);
  CHECK(t.apply(report(3, 1.0, 6.0)) == ThreatApplied::moved);
  CHECK(t.apply(withdrawal(0)) == ThreatApplied::withdrawn);
  CHECK(t.apply(report(1000, 0.0, 5.0)) == ThreatApplied::added);
}

TEST_CASE("threat batch: drained in generation order, stable, withdrawals last", "[executive][threats]") {
  ThreatBatch b;
  b.add(report(1, 0.0, 1.0, 5));
  b.add(withdrawal(2));
  b.add(report(3, 0.0, 1.0, 2));
  b.add(report(4, 0.0, 1.0, 2));  // same generation as 3: stays after it
  b.add(report(5, 0.0, 1.0, 9));
  std::vector<std::int32_t> order;
  b.drain([&](const ThreatChange& c) { order.push_back(c.id); });
  CHECK(order == std::vector<std::int32_t>{3, 4, 1, 5, 2});
  CHECK(b.empty());
  // Full at its capacity.
  for (int i = 0; i < ThreatBatch::kCapacity; ++i) b.add(report(i, 0.0, 1.0, static_cast<std::uint64_t>(ThreatBatch::kCapacity - i)));
  CHECK(b.full());
  std::vector<std::uint64_t> gens;
  b.drain([&](const ThreatChange& c) { gens.push_back(c.generation); });
  REQUIRE(gens.size() == static_cast<std::size_t>(ThreatBatch::kCapacity));
  CHECK(std::is_sorted(gens.begin(), gens.end()));
}

TEST_CASE("threat table: the same id from two sources is two threats, each withdrawn by its own source only", "[executive][threats]") {
  ThreatTable t;
  ThreatChange a = report(0, 100.0, 50.0);
  a.source = 1;
  ThreatChange b = report(0, 900.0, 80.0);
  b.source = 2;
  KnownThreat ka, kb;
  CHECK(t.apply(a, &ka) == ThreatApplied::added);
  CHECK(t.apply(b, &kb) == ThreatApplied::added);
  REQUIRE(t.size() == 2);
  // The first keeps its id as the core's; the second gets a spare one, so the core tells them apart.
  CHECK(ka.core_id == 0);
  CHECK(kb.core_id == kFirstSpareCoreId);
  CHECK(t.by_core_id(kFirstSpareCoreId)->source == 2);
  CHECK(t.by_core_id(kFirstSpareCoreId)->center_m.x == 900.0);
  // Source 2 moving its threat 0 moves its own, not source 1's.
  b.center_m = {950.0, 0.0};
  CHECK(t.apply(b, &kb) == ThreatApplied::moved);
  CHECK(kb.core_id == kFirstSpareCoreId);
  CHECK(t.by_core_id(0)->center_m.x == 100.0);
  // Source 1 withdrawing its threat 0 leaves source 2's.
  ThreatChange gone = withdrawal(0);
  gone.source = 1;
  KnownThreat kg;
  CHECK(t.apply(gone, &kg) == ThreatApplied::withdrawn);
  CHECK(kg.core_id == 0);
  REQUIRE(t.size() == 1);
  CHECK(t.known()[0].source == 2);
  CHECK(t.known()[0].center_m.x == 950.0);
  CHECK(t.apply(gone) == ThreatApplied::not_known);
  // A third source's id that equals a spare core id in use still gets a unique core id.
  ThreatChange c = report(kFirstSpareCoreId, 0.0, 5.0);
  c.source = 3;
  KnownThreat kc;
  CHECK(t.apply(c, &kc) == ThreatApplied::added);
  CHECK(kc.core_id != kFirstSpareCoreId);
  CHECK(t.by_core_id(kc.core_id)->source == 3);
}

TEST_CASE("threat table: one source's new ids beyond its quota are refused, another source's still come in", "[executive][threats][security]") {
  ThreatTable t;
  t.set_per_source(3);
  ThreatChange c = report(0, 0.0, 5.0);
  c.source = 2;
  for (int i = 0; i < 3; ++i) {
    c.id = i;
    REQUIRE(t.apply(c) == ThreatApplied::added);
  }
  c.id = 3;
  CHECK(t.apply(c) == ThreatApplied::source_full);
  c.id = 1;
  CHECK(t.apply(c) == ThreatApplied::moved);  // a known one still moves
  ThreatChange real = report(0, 100.0, 50.0);
  real.source = 1;
  CHECK(t.apply(real) == ThreatApplied::added);
  CHECK(t.count_of(2) == 3);
  CHECK(t.count_of(1) == 1);
}

TEST_CASE("pending threats: put replaces by key, remove by key, overflow is sticky", "[executive][threats][security]") {
  PendingThreats p;
  CHECK_FALSE(p.unknown());
  ThreatChange c = report(5, 0.0, 5.0);
  REQUIRE(p.put(c));
  c.radius_m = 9.0;
  REQUIRE(p.put(c));
  CHECK(p.size() == 1);
  CHECK(p.unknown());
  CHECK_FALSE(p.remove(1, 5));  // another source's id 5
  CHECK(p.remove(0, 5));
  CHECK_FALSE(p.unknown());
  for (int i = 0; i < PendingThreats::kCapacity; ++i) REQUIRE(p.put(report(i, 0.0, 1.0)));
  CHECK_FALSE(p.put(report(1000, 0.0, 1.0)));
  p.take_while([](const ThreatChange&) { return true; });
  CHECK(p.size() == 0);
  CHECK(p.overflowed());
  CHECK(p.unknown());
}
