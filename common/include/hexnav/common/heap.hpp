#pragma once

#include <cstddef>

namespace hexnav {

// Keeps freed heap memory in the process for reuse instead of handing it back to the kernel.
//
// A plan allocates its tables afresh (at 100x100 about 3 MB: the colony's weight and product
// tables, the cell graph, the goal field). glibc serves blocks that large with fresh mmap()
// pages and trims the freed top of the heap, so every plan pays one page fault per 4 KiB it
// touches; on a virtualised machine a fault costs 10-20 us, more than the colony's work at
// 100x100 (docs/mission-planner.md#icaco-at-scale). After this call blocks up to
// `mmap_threshold` come from the heap and freed memory stays there, so the second plan reuses
// the first one's pages. The long-running processes that plan call it first thing
// (hexnav-mission-planner, hexnav). The price is that memory freed after a peak is not
// returned to the system while the process runs.
//
// Returns true when applied (glibc); false elsewhere, a no-op.
bool retain_freed_memory(std::size_t mmap_threshold = std::size_t{32} << 20);

}  // namespace hexnav
