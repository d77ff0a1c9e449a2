// Heap allocations made by ThreatField queries. This file replaces the global operator new /
// delete (every variant) with counting versions and, where no sanitizer owns malloc, also
// interposes the malloc family: Eigen's aligned allocator and C code call malloc directly, so
// counting operator new alone could miss them. It therefore has an executable of its own.
#include "hexnav/common/threat_field.hpp"

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>

#include "hexnav/common/rng.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HEXNAV_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define HEXNAV_COUNT_MALLOC 0
#endif
#endif
#ifndef HEXNAV_COUNT_MALLOC
#define HEXNAV_COUNT_MALLOC 1
#endif

namespace {

// The replacements are noinline: inlined into a caller, GCC sees free() meet operator new
// and warns (-Wmismatched-new-delete).
// Plain globals: Catch2 runs test cases on one thread, and counting is switched on only
// around the code under test.
bool g_counting = false;
std::uint64_t g_news = 0;
std::uint64_t g_mallocs = 0;

void* counted_new(std::size_t size) {
  if (g_counting) ++g_news;
  return std::malloc(size == 0 ? 1 : size);
}

void* counted_new_aligned(std::size_t size, std::align_val_t align) {
  if (g_counting) ++g_news;
  const auto a = static_cast<std::size_t>(align);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = ((size == 0 ? 1 : size) + a - 1) / a * a;
  return std::aligned_alloc(a, rounded);
}

struct Window {
  std::uint64_t news = 0;
  std::uint64_t mallocs = 0;
};

template <typename F>
Window count_allocations(F&& f) {
  const std::uint64_t news0 = g_news;
  const std::uint64_t mallocs0 = g_mallocs;
  g_counting = true;
  f();
  g_counting = false;
  return {g_news - news0, g_mallocs - mallocs0};
}

}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  if (void* p = counted_new(size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  if (void* p = counted_new(size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_new(size); }
[[gnu::noinline]] void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_new(size); }
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = counted_new_aligned(size, align)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size, std::align_val_t align) {
  if (void* p = counted_new_aligned(size, align)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_new_aligned(size, align);
}
[[gnu::noinline]] void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_new_aligned(size, align);
}

[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#if HEXNAV_COUNT_MALLOC
// glibc exports its allocator under these names; definitions of malloc & co. in the
// executable take precedence over libc's for every shared library (FCL, libstdc++, libccd).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  if (g_counting) ++g_mallocs;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting) ++g_mallocs;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_counting) ++g_mallocs;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  if (g_counting) ++g_mallocs;
  return __libc_memalign(align, size);
}
void* memalign(std::size_t align, std::size_t size) {
  if (g_counting) ++g_mallocs;
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  if (g_counting) ++g_mallocs;
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif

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
  const Window w = count_allocations([] {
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
    const Window w = count_allocations([&] {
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
  const Window w = count_allocations([&] {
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
