#pragma once

// The pop-ups the executive service knows (docs/executive.md#threats): a fixed table of the live
// threats, by (source, id), which outlives missions (each new mission's Executive is given every threat
// known when it is swapped in), and the batch that puts one poll's changes in the order they
// were written. Plain values in and out, fixed capacity: nothing here allocates, blocks or
// throws, and nothing touches DDS. Used by the input stage on the loop thread only.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "hexnav/common/vec2.hpp"

namespace hexnav::executive::adapter {

// The most pop-ups a ReplanRequest carries (idl/replan_request.idl: sequence<Disk, 64>), and so
// the most the service keeps and gives an Executive (popup_capacity).
inline constexpr int kMaxThreats = 64;

// A threat is named by its source and its id within that source (ThreatReport's key,
// docs/dds.md#topics): two sources reporting the same id are two threats. The executive core
// names pop-ups by one int32 (Executive::report_popup), so the table gives each known threat a
// core id of its own: its threat_id when no other known threat has that core id (one source:
// the ids the core sees are the wire's, as in hexnav fly), else the first free one from
// kFirstSpareCoreId up.
inline constexpr std::int32_t kFirstSpareCoreId = 1 << 30;

// What a report may claim and a source may hold (docs/executive.md#threats; hexnav-executive
// --threat-per-source, --threat-max-radius, --threat-max-center): a report beyond them is
// implausible (rejected and counted), a source beyond its quota is refused its new ids, so one
// source's reports cannot fill the table for every other.
struct ThreatLimits {
  int per_source = 16;             // live threats one source may have in the table
  double max_radius_m = 10000.0;   // a larger radius is implausible (a 1e6 m disk ends any flight)
  double max_center_m = 1000000.0; // |x| or |y| of the centre beyond this is implausible
  // Their ranges: service_params() (service.hpp), which validates them with the other options.
};

struct KnownThreat {
  std::uint32_t source = 0;
  std::int32_t id = -1;       // the source's threat_id
  std::int32_t core_id = -1;  // the id the Executive knows it by
  Vec2 center_m;
  double radius_m = 0.0;
};

// One report or withdrawal of a threat instance.
struct ThreatChange {
  bool withdraw = false;
  std::uint32_t source = 0;
  std::int32_t id = -1;
  Vec2 center_m;
  double radius_m = 0.0;
  // Orders a batch: ThreatReport.generation, the order the simulator wrote them in (a
  // withdrawal sorts after every report: an instance's state is its latest).
  std::uint64_t generation = 0;
};

enum class ThreatApplied : std::uint8_t {
  added,      // a new id, now known
  moved,      // a known id, its centre and radius replaced
  withdrawn,  // a known id, now gone
  not_known,  // a withdrawal of an id not known: nothing changed
  full,       // a new id while kMaxThreats are known: refused
  source_full,  // a new id of a source that has ThreatLimits::per_source known already: refused
};

class ThreatTable {
 public:
  static constexpr int kCapacity = kMaxThreats;

  // Applies c; the entry it added, moved or withdrew (its core_id) is *entry when given.
  ThreatApplied apply(const ThreatChange& c, KnownThreat* entry = nullptr) noexcept;
  void set_per_source(int n) noexcept { per_source_ = n; }
  int per_source() const noexcept { return per_source_; }
  // Known threats of `source`.
  int count_of(std::uint32_t source) const noexcept;
  // The known threat with that core id, or nullptr.
  const KnownThreat* by_core_id(std::int32_t core_id) const noexcept;
  void clear() noexcept { count_ = 0; }

  // The known threats. A withdrawal moves the last entry into the freed slot: the order is the
  // order of report_popup calls the executive has seen, which the next mission replays.
  std::span<const KnownThreat> known() const noexcept { return {entries_.data(), static_cast<std::size_t>(count_)}; }
  int size() const noexcept { return count_; }

 private:
  bool core_id_used(std::int32_t core_id) const noexcept;
  std::array<KnownThreat, kCapacity> entries_{};
  int count_ = 0;
  int per_source_ = ThreatLimits{}.per_source;
};

// Threats the table could not take (it was full): kept here, in arrival order, until there is
// room (each end_threats() moves them in) or their instance is withdrawn. While any is here, or
// this overflowed too, the executive holds (Reason::threats_unknown): it never flies on while
// a threat it was told of is not in its field.
class PendingThreats {
 public:
  static constexpr int kCapacity = kMaxThreats;
  // Adds or replaces (same source and id); false when full: overflowed() then stays true for
  // the rest of the run (a threat was lost: the executive holds until restarted).
  bool put(const ThreatChange& c) noexcept;
  // Removes the pending report of (source, id); true when there was one.
  bool remove(std::uint32_t source, std::int32_t id) noexcept;
  // Calls f(const ThreatChange&) -> bool for each in order; those f returns true for are removed.
  template <class F>
  void take_while(F&& f) noexcept {
    int kept = 0;
    for (int i = 0; i < count_; ++i) {
      const ThreatChange c = changes_[static_cast<std::size_t>(i)];
      if (!f(c)) changes_[static_cast<std::size_t>(kept++)] = c;
    }
    count_ = kept;
  }
  int size() const noexcept { return count_; }
  bool overflowed() const noexcept { return overflowed_; }
  // Whether the executive must hold.
  bool unknown() const noexcept { return count_ > 0 || overflowed_; }

 private:
  std::array<ThreatChange, kCapacity> changes_{};
  int count_ = 0;
  bool overflowed_ = false;
};

// The threat changes of one poll, applied in generation order whatever order the reader
// returned the instances in: the executive's pop-up table then matches `hexnav fly`'s.
class ThreatBatch {
 public:
  static constexpr int kCapacity = 128;

  bool full() const noexcept { return count_ == kCapacity; }
  bool empty() const noexcept { return count_ == 0; }
  int size() const noexcept { return count_; }
  // Precondition: !full() (drain first).
  void add(const ThreatChange& c) noexcept;
  // Sorts by generation (stable: equal generations keep their order), calls f(const
  // ThreatChange&) for each and empties the batch.
  template <class F>
  void drain(F&& f) noexcept {
    sort();
    for (int i = 0; i < count_; ++i) f(changes_[static_cast<std::size_t>(i)]);
    count_ = 0;
  }

 private:
  void sort() noexcept;
  std::array<ThreatChange, kCapacity> changes_{};
  int count_ = 0;
};

}  // namespace hexnav::executive::adapter
