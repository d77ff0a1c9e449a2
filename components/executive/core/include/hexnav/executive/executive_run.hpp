#pragma once

// The executive's state across missions (docs/executive.md#state-across-missions): what a
// service that flies one mission after another keeps while its missions' Executives come and
// go. It owns the one threat table (lent to each Executive) and knows the Executive flying now,
// which continues the run of the one before it (its counters). Threats reported before the first
// mission are in the table and so the first mission's; a new mission is given every threat known
// when it begins. The Executives stay their owner's (built and freed off the loop). No allocation
// after construction, no blocking, no throwing.

#include <cstdint>

#include "hexnav/common/vec2.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/executive/threat_table.hpp"

namespace hexnav::executive {

class ExecutiveRun {
 public:
  // threat_capacity: the most threats known at once (at most every Executive's popup_capacity).
  explicit ExecutiveRun(int threat_capacity) : threats_(threat_capacity) {}
  ExecutiveRun(const ExecutiveRun&) = delete;
  ExecutiveRun& operator=(const ExecutiveRun&) = delete;

  // The most live threats one source may have (< 1: no quota).
  void set_per_source(int n) noexcept { threats_.set_per_source(n); }

  // At a tick boundary: `next` flies from now on. It continues the run (the counters of the one
  // flying until now, Executive::continue_run) and is lent the table (Executive::use_threat_table).
  // The one before is no longer used here: its owner may free it.
  void begin(Executive& next) noexcept {
    if (current_ != nullptr) next.continue_run(*current_);
    next.use_threat_table(threats_);
    current_ = &next;
  }
  // The Executive flying now (nullptr before the first begin()).
  Executive* executive() noexcept { return current_; }
  const Executive* executive() const noexcept { return current_; }

  // A threat report or withdrawal, with or without an Executive: into the table, and the flying
  // Executive's field (which counts its refusals).
  ThreatApplied report(std::uint32_t source, std::int32_t id, Vec2 center_m, double radius_m) noexcept {
    return current_ != nullptr ? current_->report_threat(source, id, center_m, radius_m) : threats_.report(source, id, center_m, radius_m);
  }
  ThreatApplied withdraw(std::uint32_t source, std::int32_t id) noexcept {
    return current_ != nullptr ? current_->withdraw_threat(source, id) : threats_.withdraw(source, id);
  }
  const ThreatTable& threats() const noexcept { return threats_; }

  // The run's counters, over every Executive begun (zero before the first).
  RunCounters counters() const noexcept { return current_ != nullptr ? current_->run_counters() : RunCounters{}; }

 private:
  ThreatTable threats_;
  Executive* current_ = nullptr;
};

}  // namespace hexnav::executive
