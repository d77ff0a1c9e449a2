#include "hexnav/executive/adapter/threat_table.hpp"

#include <cassert>
#include <cmath>

namespace hexnav::executive::adapter {

bool ThreatTable::core_id_used(std::int32_t core_id) const noexcept {
  for (int i = 0; i < count_; ++i) {
    if (entries_[static_cast<std::size_t>(i)].core_id == core_id) return true;
  }
  return false;
}

const KnownThreat* ThreatTable::by_core_id(std::int32_t core_id) const noexcept {
  for (int i = 0; i < count_; ++i) {
    if (entries_[static_cast<std::size_t>(i)].core_id == core_id) return &entries_[static_cast<std::size_t>(i)];
  }
  return nullptr;
}

int ThreatTable::count_of(std::uint32_t source) const noexcept {
  int n = 0;
  for (int i = 0; i < count_; ++i) n += entries_[static_cast<std::size_t>(i)].source == source;
  return n;
}

ThreatApplied ThreatTable::apply(const ThreatChange& c, KnownThreat* entry) noexcept {
  int slot = -1;
  for (int i = 0; i < count_; ++i) {
    const KnownThreat& k = entries_[static_cast<std::size_t>(i)];
    if (k.source == c.source && k.id == c.id) slot = i;
  }
  if (c.withdraw) {
    if (slot < 0) return ThreatApplied::not_known;
    if (entry != nullptr) *entry = entries_[static_cast<std::size_t>(slot)];
    entries_[static_cast<std::size_t>(slot)] = entries_[static_cast<std::size_t>(count_ - 1)];
    --count_;
    return ThreatApplied::withdrawn;
  }
  const bool known = slot >= 0;
  std::int32_t core_id = known ? entries_[static_cast<std::size_t>(slot)].core_id : c.id;
  if (!known) {
    if (count_of(c.source) >= per_source_) return ThreatApplied::source_full;
    if (count_ >= kCapacity) return ThreatApplied::full;
    // At most kCapacity ids are in use, so a free one is found within kCapacity + 1 tries.
    if (core_id_used(core_id)) {
      core_id = kFirstSpareCoreId;
      while (core_id_used(core_id)) ++core_id;
    }
    slot = count_++;
  }
  KnownThreat& k = entries_[static_cast<std::size_t>(slot)];
  k = {c.source, c.id, core_id, c.center_m, c.radius_m};
  if (entry != nullptr) *entry = k;
  return known ? ThreatApplied::moved : ThreatApplied::added;
}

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
