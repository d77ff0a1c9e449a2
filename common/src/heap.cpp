#include "hexnav/common/heap.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <climits>

namespace hexnav {

bool retain_freed_memory(std::size_t mmap_threshold) {
#if defined(__GLIBC__)
  // glibc caps M_MMAP_THRESHOLD at 32 MiB on 64-bit (HEAP_MAX_SIZE / 2); larger values fail.
  const auto threshold = static_cast<int>(std::min<std::size_t>(mmap_threshold, std::size_t{32} << 20));
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, threshold) == 1;
  // Never trim the heap top (the largest int: ~2 GiB of free top before a trim).
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
  return mmap_ok && trim_ok;
#else
  (void)mmap_threshold;
  return false;
#endif
}

}  // namespace hexnav
