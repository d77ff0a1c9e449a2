#include "hexnav/executive/threat_table.hpp"

#include <cmath>

namespace hexnav::executive {

ThreatTable::ThreatTable(int capacity, int per_source) : entries_(static_cast<std::size_t>(capacity < 0 ? 0 : capacity)) {
  set_per_source(per_source);
}

int ThreatTable::slot_of(std::uint32_t source, std::int32_t id) const noexcept {
  for (int i = 0; i < count_; ++i) {
    const KnownPopup& k = entries_[static_cast<std::size_t>(i)];
    if (k.source == source && k.id == id) return i;
  }
  return -1;
}

const KnownPopup* ThreatTable::find(std::uint32_t source, std::int32_t id) const noexcept {
  const int i = slot_of(source, id);
  return i < 0 ? nullptr : &entries_[static_cast<std::size_t>(i)];
}

int ThreatTable::count_of(std::uint32_t source) const noexcept {
  int n = 0;
  for (int i = 0; i < count_; ++i) n += entries_[static_cast<std::size_t>(i)].source == source;
  return n;
}

ThreatApplied ThreatTable::report(std::uint32_t source, std::int32_t id, Vec2 center_m, double radius_m, int* slot) noexcept {
  if (id < 0 || !std::isfinite(center_m.x) || !std::isfinite(center_m.y) || !std::isfinite(radius_m) || radius_m <= 0.0 || radius_m > 1e6)
    return ThreatApplied::invalid;
  int i = slot_of(source, id);
  const bool known = i >= 0;
  if (!known) {
    if (per_source_ < capacity() && count_of(source) >= per_source_) return ThreatApplied::source_full;
    if (full()) return ThreatApplied::full;
    i = count_++;
  }
  entries_[static_cast<std::size_t>(i)] = {id, center_m, radius_m, source};
  if (slot != nullptr) *slot = i;
  return known ? ThreatApplied::moved : ThreatApplied::added;
}

ThreatApplied ThreatTable::withdraw(std::uint32_t source, std::int32_t id, int* slot) noexcept {
  const int i = slot_of(source, id);
  if (i < 0) return ThreatApplied::not_known;
  entries_[static_cast<std::size_t>(i)] = entries_[static_cast<std::size_t>(count_ - 1)];
  --count_;
  if (slot != nullptr) *slot = i;
  return ThreatApplied::withdrawn;
}

}  // namespace hexnav::executive
