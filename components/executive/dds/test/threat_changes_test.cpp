// The service's threat changes before the core's table (threat_changes.hpp): the batch and the
// pending reports, plain values, no domain. The table itself is the core's
// (components/executive/core/test/threat_table_test.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "hexnav/executive/adapter/threat_changes.hpp"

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

}  // namespace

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
