#pragma once

// TopicTap: a read-only DDS participant's readers on every hexnav topic (docs/bridge.md), taking
// each sample once as Cyclone received it (its serialised form, dds_takecdr) and decoded into the
// topic's C type from that same serialised form. hexnav-bridge and the recorders of
// `hexnav mission --record` / `hexnav-bridge --record` are built on it. It writes nothing.
//
// Readers use each topic's hexnav QoS (so they match its writers; durable topics hand a late
// joiner their current state) with a keep-all history, so a tap that falls behind (a lockstep
// flight runs 50-100x real time) loses nothing: the samples wait in the reader, the writers are
// not held back (their own keep-last history decides what they keep). A reader DDS Security does not allow (a role without read
// permission for the topic) is skipped and named in skipped(); the others run.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/dds/entity.hpp"

namespace hexnav::bridge {

struct TapSample {
  std::string_view topic;   // "hexnav/vehicle_state"
  std::string_view cdr;     // encapsulation header + XCDR1 payload (valid data only, else key only)
  const void* sample;       // the topic's C type (hexnav_msg_*), decoded; key fields only when !valid
  bool valid;               // info.valid_data
  bool disposed;            // instance_state NOT_ALIVE_DISPOSED
  std::int64_t source_time_ns;  // the writer's source timestamp (wall clock)
};

class TopicTap {
 public:
  // Readers on `topics` (names of hexnav topics; empty: all of them) in participant p.
  TopicTap(const dds::Participant& p, const std::vector<std::string>& topics = {});
  ~TopicTap();
  TopicTap(const TopicTap&) = delete;
  TopicTap& operator=(const TopicTap&) = delete;

  // Waits up to `timeout` for data (or for wake()), takes every waiting sample of every reader
  // and calls f for each. Returns how many were taken.
  int poll(dds_duration_t timeout, const std::function<void(const TapSample&)>& f);
  // Makes a poll() waiting in another thread return at once.
  void wake();

  const std::vector<std::string>& readers() const { return readers_; }  // the topics it reads
  const std::vector<std::string>& skipped() const { return skipped_; }  // "topic: why"
  // Secured: samples of a per-vehicle (or per-source) topic whose writer is not in the partition
  // their vehicle_id / source_id names (docs/security.md#vehicles-are-separated): dropped, never
  // given to poll()'s f. Read on the polling thread.
  unsigned long long forged() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> readers_, skipped_;
};

}  // namespace hexnav::bridge
