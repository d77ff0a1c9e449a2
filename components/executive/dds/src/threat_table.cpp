#include "hexnav/executive/adapter/threat_table.hpp"

#include <cassert>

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
