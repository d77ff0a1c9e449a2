#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "hexnav/dds/entity.hpp"
#include "hexnav/dds/qos.hpp"
#include "hexnav/dds/topics.hpp"

namespace hexnav::dds {

// A sample of a generated type that owns its sequences and strings (freed on destruction).
// Taking into the same Sample again reuses its buffers: Cyclone reallocates a sequence only
// when the incoming one is longer than its _maximum (docs/dds.md#allocation), so a Sample
// reserved once is taken into without allocating.
template <class T>
class Sample {
 public:
  Sample() { std::memset(&v_, 0, sizeof v_); }
  ~Sample() { dds_sample_free(&v_, TopicTraits<T>::descriptor(), DDS_FREE_CONTENTS); }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;

  T& operator*() { return v_; }
  const T& operator*() const { return v_; }
  T* operator->() { return &v_; }
  const T* operator->() const { return &v_; }
  T* get() { return &v_; }
  const T* get() const { return &v_; }
  // Exchanges contents (buffers move with them).
  void swap(Sample& o) noexcept { std::swap(v_, o.v_); }

 private:
  T v_;
};

// Gives a sequence field room for n elements once, so takes into it never allocate (the
// buffer is freed with the Sample that owns it).
template <class Seq>
void reserve(Seq& seq, uint32_t n) {
  if (seq._maximum >= n) return;
  using Elem = std::remove_pointer_t<decltype(seq._buffer)>;
  if (seq._release && seq._buffer) dds_free(seq._buffer);
  seq._buffer = static_cast<Elem*>(dds_alloc(sizeof(Elem) * n));
  seq._maximum = n;
  seq._length = 0;
  seq._release = true;
}

template <class T>
class Topic : public Entity {
 public:
  Topic(const Participant& p, const Qos& qos, const char* name = TopicTraits<T>::name)
      : Entity(check(dds_create_topic(p.handle(), TopicTraits<T>::descriptor(), name, qos.get(), nullptr), name)),
        name_(name) {}
  const char* name() const { return name_; }

 private:
  const char* name_;
};

dds_return_t matched_publications(dds_entity_t reader) noexcept;
dds_return_t matched_subscriptions(dds_entity_t writer) noexcept;
// Polls a matched count until it reaches n or timeout passes; true when reached.
bool wait_matched(dds_entity_t endpoint, bool is_writer, int n, dds_duration_t timeout) noexcept;
// Cyclone's statistic "rexmit_bytes" of a writer: the bytes it has sent again because a reader
// asked (NACK); -1 when Cyclone does not say. Allocates (dds_create_statistics): not in a loop.
long long writer_rexmit_bytes(dds_entity_t writer) noexcept;

// A publisher or subscriber in one partition, for an endpoint in it (docs/dds.md#partitions):
// the PARTITION policy is theirs in DDS, Cyclone ignores it on a writer's or reader's own QoS.
// An empty name: no entity (the endpoint is the participant's, in the default partition).
Entity partition_group(const Participant& p, bool publisher, const std::string& partition);
// In every one of `partitions` ("" is the default partition; none: no entity, as above).
Entity partition_group(const Participant& p, bool publisher, const std::vector<std::string>& partitions);

// The partition a vehicle's data is written in when the process is secured: "v<id>"
// (docs/security.md#vehicles-are-separated); empty (the default partition) when plain, so plain
// and the Fast DDS / ROS 2 interop see the topics as before.
std::string vehicle_partition(std::uint32_t vehicle_id);
// The partition a threat source writes its reports in when secured: "src<id>"; empty when plain.
std::string source_partition(std::uint32_t source_id);
// What a reader that takes every vehicle's (or source's) data subscribes when secured: "*".
std::string any_partition();
// A fleet's SimClock (lockstep and real time): plain, vehicle N's clock is written in partition
// "v<N>" only and its executive reads the default partition and "v<N>" (clock_reader_partitions),
// so each clock reaches its own vehicle's executive alone, not every executive of the fleet
// (docs/dds.md#lockstep: a fleet's tick is as many packets fewer); observers read it in "*". A
// lone vehicle's clock stays in the default partition. Secured: "" and {""}, as before (the
// permissions grant the clock in the default partition).
std::string fleet_clock_partition(std::uint32_t vehicle_id);
std::vector<std::string> clock_reader_partitions(std::uint32_t vehicle_id);
// A lockstep fleet's VehicleState: vehicle N's is written in partition "v<N>", plain too, and an
// executive in lockstep reads its own vehicle's only (lockstep_state_partitions: plain the
// default partition and "v<N>", secured "v<N>"): the other vehicles' states of a tick come in
// its clock (SimClock.sky), so a state reaches its own executive alone, not every executive of
// the fleet (docs/dds.md#lockstep). Observers read them in "*". A lone vehicle's state stays in
// vehicle_partition (the default partition when plain).
std::string fleet_state_partition(std::uint32_t vehicle_id);
std::vector<std::string> lockstep_state_partitions(std::uint32_t vehicle_id);

template <class T>
class Writer : public Entity {
 public:
  Writer(const Participant& p, const Topic<T>& topic, const Qos& qos)
      : Entity(check(dds_create_writer(p.handle(), topic.handle(), qos.get(), nullptr), topic.name())) {}
  // In `partition` (empty: the default one, as above).
  Writer(const Participant& p, const Topic<T>& topic, const Qos& qos, const std::string& partition)
      : Writer(partition_group(p, true, partition), p, topic, qos) {}
  dds_return_t write(const T& s) noexcept { return dds_write(handle(), &s); }
  // Disposes the instance whose key fields `key` carries: readers see a not-alive notice.
  dds_return_t dispose(const T& key) noexcept { return dds_dispose(handle(), &key); }
  dds_return_t unregister(const T& key) noexcept { return dds_unregister_instance(handle(), &key); }
  int matched() const noexcept { return matched_subscriptions(handle()); }
  bool wait_for_readers(int n, dds_duration_t timeout) const noexcept { return wait_matched(handle(), true, n, timeout); }
  long long rexmit_bytes() const noexcept { return writer_rexmit_bytes(handle()); }

 private:
  Writer(Entity&& group, const Participant& p, const Topic<T>& topic, const Qos& qos)
      : Entity(check(dds_create_writer(group ? group.handle() : p.handle(), topic.handle(), qos.get(), nullptr), topic.name())),
        group_(std::move(group)) {}
  Entity group_;  // the publisher of a partitioned writer (deleting it deletes the writer too)
};

// Who may speak for whom (docs/security.md#vehicles-are-separated): the partitions of a reader's
// matched writers, in a fixed table. A writer's partitions are what its permissions granted
// (Cyclone refuses a writer in a partition its role may not publish in, and a remote one is not
// matched), so a sample whose vehicle_id / source_id names a partition its writer is not in is a
// forgery.
//
// The table is filled off the reader's loop: a reader made with this table (Reader's
// constructor taking a WriterPartitions) has a SUBSCRIPTION_MATCHED listener, which Cyclone calls
// on its own thread when a writer matches, before that writer's first sample can reach the
// reader (ddsi's reader_add_connection calls it before proxy_writer_add_connection); it looks the
// writer up there (dds_get_matched_publication_data: that allocates, inside Cyclone) and
// publishes the writer's hexnav partitions (v<N>, src<N>) in a slot of the table. check() on the
// loop reads the table only: lock-free (a sequence count per slot), bounded (kWriters slots), no
// allocation, no Cyclone call. A writer the table does not know (its look-up failed, or more than
// kWriters writers matched at once) is `unknown`: the callers reject its samples (counted), they
// never look it up on the loop.
class WriterPartitions {
 public:
  static constexpr int kWriters = 64;     // writers known at once (a gone writer's slot is reused first)
  static constexpr int kPartitions = 4;   // hexnav partitions remembered per writer (others are ignored)
  enum class Prefix : std::uint32_t { vehicle = 1, source = 2 };  // "v<N>", "src<N>"
  enum class Verdict { in, not_in, unknown };

  // The table (its mutex and slots) is handed to Cyclone's threads, whose listener calls run
  // on them, and back, through Cyclone's internals (dds_create_reader, and dds_delete waiting
  // for a listener call in progress), which ThreadSanitizer cannot see (libddsc is not
  // instrumented). So the ordering is also stated in hexnav's own atomics: the constructor
  // releases, every listener call acquires on entry and releases on exit, the destructor (after
  // the reader's deletion) acquires.
  WriterPartitions() noexcept { listener_calls_.store(0, std::memory_order_release); }
  ~WriterPartitions() { (void)listener_calls_.load(std::memory_order_acquire); }
  WriterPartitions(const WriterPartitions&) = delete;
  WriterPartitions& operator=(const WriterPartitions&) = delete;

  // Whether the writer of the sample `info` describes is in partition <prefix><id> (`in` for a
  // NOT_ALIVE_NO_WRITERS notice: the reader's own, no writer to check). Any thread; the loop's:
  // lock-free, no allocation.
  Verdict check(const dds_sample_info_t& info, Prefix prefix, std::uint32_t id) const noexcept;
  bool writer_in(const dds_sample_info_t& info, Prefix prefix, std::uint32_t id) const noexcept {
    return check(info, prefix, id) == Verdict::in;
  }

  // Off the loop (the listener; tests): looks `writer`, matched by `reader`, up into the table.
  // False when Cyclone does not know it (any more) or every slot holds a live writer.
  bool resolve(dds_entity_t reader, dds_instance_handle_t writer) noexcept;
  // The writer left (unmatched): its slot is reused first. Its samples still waiting are judged
  // by its entry until the slot is reused.
  void forget(dds_instance_handle_t writer) noexcept;
  // A listener (dds_create_listener: allocates) whose SUBSCRIPTION_MATCHED callback resolves and
  // forgets writers in this table; for dds_create_reader, then dds_delete_listener. The table
  // must outlive the reader.
  dds_listener_t* make_listener() noexcept;

  // Writers looked up (once per writer, never per sample), and look-ups that failed or found no
  // free slot (their samples are `unknown`).
  unsigned long long lookups() const noexcept { return lookups_.load(std::memory_order_relaxed); }
  unsigned long long failures() const noexcept { return failures_.load(std::memory_order_relaxed); }

  // A partition name as the table keeps it: (prefix << 32) | id, 0 when not a hexnav one.
  static std::uint64_t encode(const char* name) noexcept;

 private:
  struct Slot {
    std::atomic<std::uint32_t> version{0};  // odd while the slot is being rewritten
    std::atomic<dds_instance_handle_t> writer{0};
    std::atomic<std::uint64_t> parts[kPartitions]{};
    bool gone = true;          // written under mutex_ only
    std::uint64_t used = 0;    // order of filling (the oldest gone slot is reused first), under mutex_
  };
  static void on_matched(dds_entity_t reader, const dds_subscription_matched_status_t status, void* arg);

  Slot slots_[kWriters];
  std::mutex mutex_;  // resolve()/forget() against each other (never taken by check())
  std::atomic<std::uint64_t> listener_calls_{0};  // the hand-over to and from Cyclone's threads (see the constructor)
  std::uint64_t fills_ = 0;
  std::atomic<unsigned long long> lookups_{0}, failures_{0};
};


// Counts of what a reader has taken (for status topics and tests).
struct ReaderCounts {
  unsigned long long valid = 0;      // samples with data
  unsigned long long not_alive = 0;  // dispose/unregister notices (valid_data false)
};

template <class T>
class Reader : public Entity {
 public:
  Reader(const Participant& p, const Topic<T>& topic, const Qos& qos) : Reader(Entity(), p, topic, qos, nullptr) {}
  // In `partition` (empty: the default one; "*": every partition).
  Reader(const Participant& p, const Topic<T>& topic, const Qos& qos, const std::string& partition)
      : Reader(partition_group(p, false, partition), p, topic, qos, nullptr) {}
  // In `partition`, its writers resolved into `writers` as they match (WriterPartitions: the
  // table must outlive the reader).
  Reader(const Participant& p, const Topic<T>& topic, const Qos& qos, const std::string& partition, WriterPartitions& writers)
      : Reader(partition_group(p, false, partition), p, topic, qos, &writers) {}
  // In every one of `partitions`.
  Reader(const Participant& p, const Topic<T>& topic, const Qos& qos, const std::vector<std::string>& partitions)
      : Reader(partition_group(p, false, partitions), p, topic, qos, nullptr) {}
  // In every one of `partitions`, its writers resolved into `writers` as they match.
  Reader(const Participant& p, const Topic<T>& topic, const Qos& qos, const std::vector<std::string>& partitions, WriterPartitions& writers)
      : Reader(partition_group(p, false, partitions), p, topic, qos, &writers) {}

  // Triggers while samples wait to be taken; attach it to a WaitSet.
  dds_entity_t data_condition() const { return data_; }
  // Whether a sample (or a not-alive notice) waits to be taken.
  bool waiting() const noexcept { return dds_triggered(data_) > 0; }

  // Takes one sample into `into`, reusing its buffers. 1: taken (check info.valid_data),
  // 0: nothing waiting, < 0: a Cyclone error.
  dds_return_t take_one(Sample<T>& into, dds_sample_info_t& info) noexcept {
    void* ptr = into.get();
    const dds_return_t n = dds_take(handle(), &ptr, &info, 1, 1);
    if (n > 0) (info.valid_data ? counts_.valid : counts_.not_alive) += 1;
    return n;
  }

  // Takes every waiting sample, calling f(const T&, const dds_sample_info_t&) for each, valid
  // or not (a not-alive notice carries only the key fields). Returns how many, or an error.
  template <class F>
  dds_return_t take_each(F&& f) noexcept {
    dds_return_t total = 0;
    dds_sample_info_t info;
    // An empty reader is the common case (a loop takes every reader it has on every wake-up):
    // its condition says so for less than a take does.
    if (!waiting()) return 0;
    for (;;) {
      const dds_return_t n = take_one(scratch_, info);
      if (n < 0) return n;
      if (n == 0) return total;
      ++total;
      f(*scratch_, info);
    }
  }

  // Takes every waiting sample and keeps the newest with data in latest(). Returns how many
  // valid samples were taken (0: latest() is unchanged), or an error.
  dds_return_t take_latest() noexcept {
    dds_return_t valid = 0;
    dds_sample_info_t info;
    if (!waiting()) return 0;
    for (;;) {
      const dds_return_t n = take_one(scratch_, info);
      if (n < 0) return n;
      if (n == 0) return valid;
      if (info.valid_data) {
        latest_.swap(scratch_);
        latest_info_ = info;
        has_latest_ = true;
        ++valid;
      }
    }
  }
  bool has_latest() const { return has_latest_; }
  const T& latest() const { return *latest_; }
  const dds_sample_info_t& latest_info() const { return latest_info_; }
  // The two buffers take_latest() alternates between, to reserve() sequence room in.
  Sample<T>& latest_buffer() { return latest_; }
  Sample<T>& scratch_buffer() { return scratch_; }

  int matched() const noexcept { return matched_publications(handle()); }
  bool wait_for_writers(int n, dds_duration_t timeout) const noexcept { return wait_matched(handle(), false, n, timeout); }
  const ReaderCounts& counts() const { return counts_; }

 private:
  Reader(Entity&& group, const Participant& p, const Topic<T>& topic, const Qos& qos, WriterPartitions* writers)
      : Entity(create(group ? group.handle() : p.handle(), topic, qos, writers)),
        group_(std::move(group)),
        data_(check(dds_create_readcondition(handle(), DDS_ANY_STATE), topic.name())) {}

  static dds_entity_t create(dds_entity_t parent, const Topic<T>& topic, const Qos& qos, WriterPartitions* writers) {
    dds_listener_t* l = writers != nullptr ? writers->make_listener() : nullptr;
    const dds_entity_t r = dds_create_reader(parent, topic.handle(), qos.get(), l);
    if (l != nullptr) dds_delete_listener(l);
    return check(r, topic.name());
  }

  Entity group_;  // the subscriber of a partitioned reader
  dds_entity_t data_;
  Sample<T> latest_;
  Sample<T> scratch_;
  dds_sample_info_t latest_info_{};
  bool has_latest_ = false;
  ReaderCounts counts_;
};

}  // namespace hexnav::dds
