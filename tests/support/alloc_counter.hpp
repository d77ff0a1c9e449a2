#pragma once
// Counts heap allocations, for tests (and benchmarks) that prove code allocates nothing.
// Include it in exactly ONE source file of an executable: it replaces the global operator new /
// delete (every variant) and, where no sanitizer owns malloc, interposes the malloc family too
// (Eigen's aligned allocator and C code such as libccd call malloc directly, so counting
// operator new alone could miss them).
//
//   const auto n = hexnav::test::count_allocations([&] { code_under_test(); });
//   CHECK(n.total() == 0);
//
// Or, for a thread the test does not run itself (a service's loop thread): make that thread
// call watch_this_thread(w) once, then switch w.counting on and off and read its counts from
// any thread.

#include <cstddef>
#include <cstdint>
#include <atomic>
#include <cstdlib>
#include <new>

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

namespace hexnav::test {

// The replacements are noinline: inlined into a caller, GCC sees free() meet operator new
// and warns (-Wmismatched-new-delete).
// Per thread: count_allocations() counts what the calling thread allocates, so library
// threads running beside it (Cyclone's receive and timer threads) do not add to the count.
inline thread_local bool g_counting = false;
inline thread_local std::uint64_t g_news = 0;
inline thread_local std::uint64_t g_mallocs = 0;

// The allocations of a watched thread, readable from any other.
struct ThreadWatch {
  std::atomic<bool> counting{false};
  std::atomic<std::uint64_t> news{0};
  std::atomic<std::uint64_t> mallocs{0};
  std::uint64_t total() const { return news.load() + mallocs.load(); }
};
inline thread_local ThreadWatch* g_watch = nullptr;
// The calling thread's allocations count in `w` (while w.counting) from now on.
inline void watch_this_thread(ThreadWatch& w) { g_watch = &w; }

inline void count_new() {
  if (g_counting) ++g_news;
  if (g_watch != nullptr && g_watch->counting.load(std::memory_order_relaxed)) g_watch->news.fetch_add(1, std::memory_order_relaxed);
}
inline void count_malloc() {
  if (g_counting) ++g_mallocs;
  if (g_watch != nullptr && g_watch->counting.load(std::memory_order_relaxed)) g_watch->mallocs.fetch_add(1, std::memory_order_relaxed);
}

inline void* counted_new(std::size_t size) {
  count_new();
  return std::malloc(size == 0 ? 1 : size);
}

inline void* counted_new_aligned(std::size_t size, std::align_val_t align) {
  count_new();
  const auto a = static_cast<std::size_t>(align);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = ((size == 0 ? 1 : size) + a - 1) / a * a;
  return std::aligned_alloc(a, rounded);
}

// Allocations the calling thread made while f ran: operator new (every variant) and, where counted, the malloc family.
struct AllocationCount {
  std::uint64_t news = 0;
  std::uint64_t mallocs = 0;
  std::uint64_t total() const { return news + mallocs; }
};

template <typename F>
AllocationCount count_allocations(F&& f) {
  const std::uint64_t news0 = g_news;
  const std::uint64_t mallocs0 = g_mallocs;
  g_counting = true;
  f();
  g_counting = false;
  return {g_news - news0, g_mallocs - mallocs0};
}

}  // namespace hexnav::test

using hexnav::test::counted_new;
using hexnav::test::counted_new_aligned;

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
  hexnav::test::count_malloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  hexnav::test::count_malloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  hexnav::test::count_malloc();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  hexnav::test::count_malloc();
  return __libc_memalign(align, size);
}
void* memalign(std::size_t align, std::size_t size) {
  hexnav::test::count_malloc();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  hexnav::test::count_malloc();
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif
