#pragma once

// Loop -> publisher hand-off of the samples too large for Cyclone to write without allocating
// (docs/executive.md#threads): ExecutiveStatus (last_error is string<255>) and ReplanRequest (up
// to 64 disks). Cyclone 0.10 pools serialised samples only up to 256 bytes, so the loop fills
// these in place and posts them here (SeqLock: lock-free for the loop), and the publisher thread
// writes them. Only the newest of each matters: a status replaces the previous one, and a
// replan request cannot be overtaken by the next because the executive makes none while one is
// pending. Samples in, writes out through the caller's functions: no DDS entity here.

#include <atomic>
#include <cstdint>
#include <memory>

#include "executive_status.h"
#include "hexnav/executive/adapter/lockfree.hpp"
#include "hexnav/executive/adapter/threat_changes.hpp"
#include "replan_request.h"

namespace hexnav::executive::adapter {

class Outbox {
 public:
  Outbox();
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;

  // ---- the loop (one thread) ----
  // The status to fill in place, then post_status().
  hexnav_msg_ExecutiveStatus& status() noexcept { return status_scratch_->msg; }
  void post_status() noexcept;
  // The replan request to fill in place (its avoid sequence has room for kMaxThreats), then
  // post_replan().
  hexnav_msg_ReplanRequest& replan() noexcept;
  void post_replan() noexcept;
  std::uint64_t statuses_posted() const noexcept { return status_serial_; }
  std::uint64_t replans_posted() const noexcept { return replan_serial_; }

  // ---- the publisher (one thread) ----
  // Blocks until something was posted (or wake() was called) after the mark `seen`; returns the
  // new mark. A futex wait: no allocation, no lock of ours.
  std::uint32_t wait(std::uint32_t seen) const noexcept;
  std::uint32_t mark() const noexcept { return posted_.load(std::memory_order_acquire); }
  // Writes what was posted since the last call: write_status(const hexnav_msg_ExecutiveStatus&)
  // and write_replan(const hexnav_msg_ReplanRequest&) return true when the write succeeded (a
  // failure is counted). Returns how many samples it wrote.
  template <class WriteStatus, class WriteReplan>
  int publish(WriteStatus&& write_status, WriteReplan&& write_replan);

  // ---- any thread ----
  // Wakes a publisher blocked in wait() (to stop it).
  void wake() noexcept;
  std::uint64_t write_errors() const noexcept { return write_errors_.load(std::memory_order_relaxed); }

 private:
  struct StatusOut {
    std::uint64_t serial = 0;
    hexnav_msg_ExecutiveStatus msg{};
  };
  struct ReplanOut {
    std::uint64_t serial = 0;
    hexnav_msg_ReplanRequest msg{};  // avoid points at `avoid` while it is filled or written
    hexnav_msg_Disk avoid[kMaxThreats] = {};
    void point_avoid() noexcept;
  };
  void failed() noexcept { write_errors_.fetch_add(1, std::memory_order_relaxed); }

  SeqLock<StatusOut> status_out_;
  SeqLock<ReplanOut> replan_out_;
  std::atomic<std::uint32_t> posted_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  // The loop's.
  std::unique_ptr<StatusOut> status_scratch_;
  std::unique_ptr<ReplanOut> replan_scratch_;
  std::uint64_t status_serial_ = 0;
  std::uint64_t replan_serial_ = 0;
  // The publisher's.
  std::unique_ptr<ReplanOut> replan_copy_;
  std::uint64_t status_written_ = 0;
  std::uint64_t replan_written_ = 0;
};

template <class WriteStatus, class WriteReplan>
int Outbox::publish(WriteStatus&& write_status, WriteReplan&& write_replan) {
  int written = 0;
  const StatusOut st = status_out_.load();
  if (st.serial != status_written_) {
    status_written_ = st.serial;
    if (!write_status(st.msg)) failed();
    ++written;
  }
  ReplanOut& rq = *replan_copy_;
  rq = replan_out_.load();
  if (rq.serial != replan_written_) {
    replan_written_ = rq.serial;
    rq.point_avoid();
    if (!write_replan(rq.msg)) failed();
    ++written;
  }
  return written;
}

}  // namespace hexnav::executive::adapter
