#pragma once

// The threat reports as the service takes them (docs/executive.md#threats), before they reach the
// one threat table of the executive core (hexnav/executive/threat_table.hpp, kept across missions
// by the service's ExecutiveRun): a report or withdrawal as a plain change, the batch that puts
// one poll's changes in the order they were written, the reports the full table could not take
// yet, and what a report may claim. Plain values in and out, fixed capacity: nothing here
// allocates, blocks or throws, and nothing touches DDS. Used by the input stage on the loop thread only.

#include <array>
#include <cstdint>
#include <span>

#include "hexnav/common/vec2.hpp"

namespace hexnav::executive::adapter {

// The most pop-ups a ReplanRequest carries (idl/replan_request.idl: sequence<Disk, 64>), and so
// the capacity of the service's threat table and every mission's popup_capacity.
inline constexpr int kMaxThreats = 64;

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
