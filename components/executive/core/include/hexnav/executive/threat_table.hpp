#pragma once

// The pop-up threats the executive knows (docs/executive.md#threats): one table, keyed by the
// threat's source and its id within that source, in the order the threats were reported. An
// Executive flies with the threats of a table: its own (hexnav fly, tests), or one lent to it by
// whoever outlives missions (the DDS service's ExecutiveRun, executive_run.hpp), so threats
// reported before a mission, or during the one before, are the next mission's too. Sized at
// construction; report() and withdraw() never allocate, block or throw.

#include <cstdint>
#include <span>
#include <vector>

#include "hexnav/common/vec2.hpp"

namespace hexnav::executive {

// A pop-up the executive knows of (from a threat report): ThreatReport's key (source, id) and
// its disk. Two sources reporting the same id are two threats.
struct KnownPopup {
  std::int32_t id = -1;
  Vec2 center_m;
  double radius_m = 0.0;
  std::uint32_t source = 0;  // 0: the one source of an offline flight (hexnav fly)
};

enum class ThreatApplied : std::uint8_t {
  added,        // a new (source, id), now known
  moved,        // a known one, its centre and radius replaced
  withdrawn,    // a known one, now gone
  not_known,    // a withdrawal of one not known: nothing changed
  full,         // a new one while capacity() are known: refused
  source_full,  // a new one of a source that has per_source() known already: refused
  invalid,      // id < 0, a centre not finite, a radius outside (0, 1e6] m: refused
};

class ThreatTable {
 public:
  // capacity: the most threats known at once; per_source: the most one source may have
  // (< 1: capacity, no quota).
  explicit ThreatTable(int capacity, int per_source = 0);

  // Adds (source, id) or moves it; *slot (when given) is its place in known().
  ThreatApplied report(std::uint32_t source, std::int32_t id, Vec2 center_m, double radius_m, int* slot = nullptr) noexcept;
  // Removes (source, id): the last entry moves into its place, *slot (when given).
  ThreatApplied withdraw(std::uint32_t source, std::int32_t id, int* slot = nullptr) noexcept;
  void clear() noexcept { count_ = 0; }

  void set_per_source(int n) noexcept { per_source_ = n < 1 ? capacity() : n; }
  int per_source() const noexcept { return per_source_; }
  int capacity() const noexcept { return static_cast<int>(entries_.size()); }
  int size() const noexcept { return count_; }
  bool full() const noexcept { return count_ >= capacity(); }
  // Known threats of `source`.
  int count_of(std::uint32_t source) const noexcept;
  // The known threat (source, id), or nullptr.
  const KnownPopup* find(std::uint32_t source, std::int32_t id) const noexcept;
  // The known threats, in the order they were reported (a withdrawal moves the last one into the
  // freed place): the order of an executive's pop-up slots, which an executive lent the table
  // takes over.
  std::span<const KnownPopup> known() const noexcept { return {entries_.data(), static_cast<std::size_t>(count_)}; }

 private:
  int slot_of(std::uint32_t source, std::int32_t id) const noexcept;
  std::vector<KnownPopup> entries_;
  int count_ = 0;
  int per_source_ = 0;
};

}  // namespace hexnav::executive
