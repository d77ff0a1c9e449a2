#include "hexnav/executive/adapter/threat_table.hpp"

#include <cassert>

namespace hexnav::executive::adapter {

ThreatApplied ThreatTable::apply(const ThreatChange& c) noexcept {
  int slot = -1;
  for (int i = 0; i < count_; ++i) {
    if (entries_[static_cast<std::size_t>(i)].id == c.id) slot = i;
  }
  if (c.withdraw) {
    if (slot < 0) return ThreatApplied::not_known;
    entries_[static_cast<std::size_t>(slot)] = entries_[static_cast<std::size_t>(count_ - 1)];
    --count_;
    return ThreatApplied::withdrawn;
  }
  const bool known = slot >= 0;
  if (!known) {
    if (count_ >= kCapacity) return ThreatApplied::full;
    slot = count_++;
  }
  entries_[static_cast<std::size_t>(slot)] = {c.id, c.center_m, c.radius_m};
  return known ? ThreatApplied::moved : ThreatApplied::added;
}

void ThreatBatch::add(const ThreatChange& c) noexcept {
  assert(!full());
  if (full()) return;
  changes_[static_cast<std::size_t>(count_++)] = c;
}

void ThreatBatch::sort() noexcept {
  // Insertion sort: stable, in place (std::stable_sort may allocate), and batches are short.
  for (int i = 1; i < count_; ++i) {
    const ThreatChange c = changes_[static_cast<std::size_t>(i)];
    int j = i;
    for (; j > 0 && changes_[static_cast<std::size_t>(j - 1)].generation > c.generation; --j) {
      changes_[static_cast<std::size_t>(j)] = changes_[static_cast<std::size_t>(j - 1)];
    }
    changes_[static_cast<std::size_t>(j)] = c;
  }
}

}  // namespace hexnav::executive::adapter
