// Heap allocations made by ThreatField queries, counted by tests/support/alloc_counter.hpp
// (which replaces operator new and malloc for the whole executable: hence its own).
#include "hexnav/common/threat_field.hpp"

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>

#include "hexnav/common/rng.hpp"

#include "alloc_counter.hpp"

using namespace hexnav;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Map test_map(Layout layout) {
  Map map(Grid(layout, 20, 20, 1000.0));
  Rng rng(1);
  for (int i = 0; i < map.grid().cell_count(); ++i) {
    if (rng.uniform01() < 0.2) map.set_obstacle(map.grid().cell(i));
  }
  return map;
}

}  // namespace

TEST_CASE("the counters see allocations", "[threat_field][alloc]") {
  const hexnav::test::AllocationCount w = hexnav::test::count_allocations([] {
    // Calls, not new-expressions: the compiler may elide a new/delete pair.
    void* p = ::operator new(24);
    ::operator delete(p);
    void* m = std::malloc(16);
    std::free(m);
  });
  CHECK(w.news == 1);
  CHECK(w.mallocs == (HEXNAV_COUNT_MALLOC ? 2u : 0u));  // operator new calls malloc
}

TEST_CASE("nearest() and nearest_along() never allocate, from the first query on", "[threat_field][alloc]") {
  for (Layout layout : {Layout::hex, Layout::square8}) {
    const Map map = test_map(layout);
    ThreatField field(map, 16);
    Rng rng(2);
    for (int s = 0; s < 10; ++s) field.set_popup(s, {rng.uniform(0.0, 19000.0), rng.uniform(0.0, 17000.0)}, 800.0);
    field.remove_popup(3);
    // Every query kind: inside and outside the grid, contact or not, ranges, masks, degenerate
    // segments.
    std::uint64_t contacts = 0;
    const hexnav::test::AllocationCount w = hexnav::test::count_allocations([&] {
      for (int i = 0; i < 2000; ++i) {
        const Vec2 a{rng.uniform(-3000.0, 22000.0), rng.uniform(-3000.0, 20000.0)};
        const Vec2 b = a + Vec2{rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0)};
        const double range = (i % 3 == 0) ? kInf : rng.uniform(0.0, 2000.0);
        const auto mask = static_cast<ThreatMask>(i % 4 == 0 ? kMaskAll : rng.below(8));
        contacts += field.nearest(a, range, mask).contact ? 1 : 0;
        contacts += field.nearest_along(a, b, range, mask).contact ? 1 : 0;
        contacts += field.nearest_along(a, a, range, mask).contact ? 1 : 0;
      }
    });
    INFO(to_string(layout));
    CHECK(contacts > 100);
    CHECK(w.news == 0);
    CHECK(w.mallocs == 0);
  }
}

TEST_CASE("set_popup, remove_popup and clear_popups never allocate", "[threat_field][alloc]") {
  const Map map = test_map(Layout::hex);
  ThreatField field(map, 32);
  Rng rng(3);
  const hexnav::test::AllocationCount w = hexnav::test::count_allocations([&] {
    for (int i = 0; i < 5000; ++i) {
      const int slot = rng.below(32);
      if (rng.below(4) == 0) {
        field.remove_popup(slot);
      } else {
        field.set_popup(slot, {rng.uniform(-1e4, 3e4), rng.uniform(-1e4, 3e4)}, rng.uniform(1.0, 3000.0));
      }
      if (i % 1000 == 999) field.clear_popups();
    }
  });
  CHECK(w.news == 0);
  CHECK(w.mallocs == 0);
}
