#include "hexnav/executive/adapter/threat_changes.hpp"

#include <cassert>

namespace hexnav::executive::adapter {

bool PendingThreats::put(const ThreatChange& c) noexcept {
  for (int i = 0; i < count_; ++i) {
    ThreatChange& p = changes_[static_cast<std::size_t>(i)];
    if (p.source == c.source && p.id == c.id) {
      p = c;
      return true;
    }
  }
  if (count_ >= kCapacity) {
    overflowed_ = true;
    return false;
  }
  changes_[static_cast<std::size_t>(count_++)] = c;
  return true;
}

bool PendingThreats::remove(std::uint32_t source, std::int32_t id) noexcept {
  bool found = false;
  take_while([&](const ThreatChange& p) {
    const bool it = p.source == source && p.id == id;
    found |= it;
    return it;
  });
  return found;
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
