#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>

#include "hexnav/common/heap.hpp"

namespace {

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerAllocator = true;  // their allocators do not read mallopt()
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitizerAllocator = true;
#else
constexpr bool kSanitizerAllocator = false;
#endif
#else
constexpr bool kSanitizerAllocator = false;
#endif

// A plan's allocation pattern in small: eight 1 MiB tables allocated, touched and freed
// together. Returns the minor page faults that took.
long faults_of_one_round() {
  constexpr std::size_t kBytes = std::size_t{1} << 20;
  const long before = minor_faults();
  unsigned char* blocks[8] = {};
  for (auto*& b : blocks) {
    b = static_cast<unsigned char*>(std::malloc(kBytes));
    REQUIRE(b != nullptr);
    std::memset(b, 1, kBytes);
  }
  volatile unsigned char sink = blocks[7][kBytes / 2];
  (void)sink;
  for (auto* b : blocks) std::free(b);
  return minor_faults() - before;
}

}  // namespace

TEST_CASE("retain_freed_memory: 8 MiB freed and allocated again is reused without page faults", "[heap]") {
#if !defined(__GLIBC__)
  CHECK_FALSE(hexnav::retain_freed_memory());
#else
  if (kSanitizerAllocator) {
    // ASan/TSan replace malloc and ignore mallopt(): nothing to observe in this build.
    (void)hexnav::retain_freed_memory();
    WARN("sanitizer build: the sanitizer's allocator ignores mallopt(), not checked");
    return;
  }
  REQUIRE(hexnav::retain_freed_memory());
  (void)faults_of_one_round();  // the first round faults its pages in
  const long again = faults_of_one_round();
  // Without the call glibc mmaps the first blocks and trims the freed heap top after the round:
  // ~2000 faults (8 MiB) every round.
  CHECK(again < 128);
#endif
}
