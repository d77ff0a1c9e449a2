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

#include <string_view>

#include <dlfcn.h>
#include <execinfo.h>
#include <unistd.h>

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
//
// Each one is traced (backtrace(3) into fixed storage, no allocation) and attributed: when the
// frame that called the allocator (the first outside the allocator and these counters) lies in
// the shared library named by attribute_to_library_of(), the allocation counts in `in_library`
// as well. A test can then hold its own code to zero allocations while bounding a library's
// (Cyclone refilling its sample pools on the thread that finds them empty). The first few traces
// are kept for print_traces() (stderr; the executable's own frames are named only when it is
// linked with -rdynamic, CMake's ENABLE_EXPORTS, which the attribution relies on too).
struct ThreadWatch {
  static constexpr int kTraces = 4;
  static constexpr int kFrames = 32;
  std::atomic<bool> counting{false};
  std::atomic<std::uint64_t> news{0};
  std::atomic<std::uint64_t> mallocs{0};
  std::atomic<std::uint64_t> in_library{0};
  std::uint64_t total() const { return news.load() + mallocs.load(); }
  // Allocations whose caller is not in the attributed library.
  std::uint64_t outside_library() const { return total() - in_library.load(); }
  // The shared object holding `symbol` (any function of it); set before counting.
  void attribute_to_library_of(const void* symbol) {
    Dl_info info{};
    if (dladdr(symbol, &info) != 0) library_base = info.dli_fbase;
  }
  const void* library_base = nullptr;
  // Written by the watched thread only, read after counting stopped.
  void* frames[kTraces][kFrames] = {};
  int depth[kTraces] = {};
  std::atomic<int> traces{0};
  void print_traces() const {
    for (int i = 0; i < traces.load() && i < kTraces; ++i) {
      static const char head[] = "--- allocation on the watched thread:\n";
      [[maybe_unused]] const auto n = ::write(2, head, sizeof head - 1);
      backtrace_symbols_fd(frames[i], depth[i], 2);
    }
  }
};
inline thread_local ThreadWatch* g_watch = nullptr;
inline thread_local bool g_in_trace = false;
// The calling thread's allocations count in `w` (while w.counting) from now on.
inline void watch_this_thread(ThreadWatch& w) {
  // backtrace() loads its unwinder on first use, which allocates: do it now, not while counting.
  void* warm[2];
  backtrace(warm, 2);
  g_watch = &w;
}

// A frame of the allocator or of these counters (named only with -rdynamic).
inline bool is_allocator_frame(const Dl_info& info) {
  if (info.dli_sname == nullptr) return false;
  const std::string_view name(info.dli_sname);
  for (std::string_view a : {"malloc", "calloc", "realloc", "aligned_alloc", "memalign", "posix_memalign"})
    if (name == a) return true;
  return name.substr(0, 4) == "_Znw" || name.substr(0, 4) == "_Zna" || name.substr(0, 15) == "_ZN6hexnav4test";
}

inline void record(ThreadWatch& w) {
  if (g_in_trace) return;
  g_in_trace = true;
  void* frames[ThreadWatch::kFrames];
  const int depth = backtrace(frames, ThreadWatch::kFrames);
  if (w.library_base != nullptr) {
    for (int f = 0; f < depth; ++f) {
      Dl_info info{};
      if (dladdr(frames[f], &info) == 0) break;
      if (is_allocator_frame(info)) continue;
      if (info.dli_fbase == w.library_base) w.in_library.fetch_add(1, std::memory_order_relaxed);
      break;
    }
  }
  const int i = w.traces.load(std::memory_order_relaxed);
  if (i < ThreadWatch::kTraces) {
    for (int f = 0; f < depth; ++f) w.frames[i][f] = frames[f];
    w.depth[i] = depth;
    w.traces.store(i + 1, std::memory_order_release);
  }
  g_in_trace = false;
}

inline void count_new() {
  if (g_counting) ++g_news;
  if (g_watch != nullptr && g_watch->counting.load(std::memory_order_relaxed)) {
    g_watch->news.fetch_add(1, std::memory_order_relaxed);
    record(*g_watch);
  }
}
inline void count_malloc() {
  if (g_counting) ++g_mallocs;
  if (g_watch != nullptr && g_watch->counting.load(std::memory_order_relaxed)) {
    g_watch->mallocs.fetch_add(1, std::memory_order_relaxed);
    record(*g_watch);
  }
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
