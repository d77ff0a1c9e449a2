#pragma once

// Lock-free hand-offs between the executive's real-time loop and its non-real-time supervisor
// thread (docs/executive.md#the-dds-service-hexnav-executive). The loop side of each never
// allocates, frees, blocks or throws; whatever allocates (building a mission, freeing one)
// happens on the other side.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <type_traits>

namespace hexnav::executive::adapter {

// A single-slot mailbox from a producer thread (which allocates) to a consumer thread (which
// must not), with a return slot for what the consumer is done with, so that it is freed by the
// producer too.
//
//   producer: post(make_unique<T>(...));  ...  collect();   // frees what came back
//   consumer: if (T* fresh = take()) { T* old = swap(current, fresh); give_back(old); }
//
// take() hands over the posted item only while the return slot is empty, so give_back() right
// after it never finds the slot full. A post() over an item not yet taken replaces it (only
// the newest matters) and returns the replaced one to the producer.
template <class T>
class Mailbox {
 public:
  Mailbox() = default;
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;
  ~Mailbox() {
    delete inbox_.load();
    delete outbox_.load();
  }

  // Producer. Returns the item it replaced (not yet taken), for the caller to free.
  std::unique_ptr<T> post(std::unique_ptr<T> item) noexcept {
    return std::unique_ptr<T>(inbox_.exchange(item.release(), std::memory_order_acq_rel));
  }
  // Producer: what the consumer gave back (or nothing).
  std::unique_ptr<T> collect() noexcept { return std::unique_ptr<T>(outbox_.exchange(nullptr, std::memory_order_acq_rel)); }
  // Producer: something posted and not yet taken.
  bool pending() const noexcept { return inbox_.load(std::memory_order_acquire) != nullptr; }

  // Consumer: the posted item, or nullptr when there is none or the return slot is still full.
  T* take() noexcept {
    if (outbox_.load(std::memory_order_acquire) != nullptr) return nullptr;
    if (inbox_.load(std::memory_order_relaxed) == nullptr) return nullptr;
    return inbox_.exchange(nullptr, std::memory_order_acq_rel);
  }
  // Consumer: hands an item back to be freed by the producer (nullptr: nothing). Only right
  // after a successful take().
  void give_back(T* item) noexcept {
    if (item != nullptr) outbox_.store(item, std::memory_order_release);
  }

 private:
  std::atomic<T*> inbox_{nullptr};
  std::atomic<T*> outbox_{nullptr};
  static_assert(std::atomic<T*>::is_always_lock_free);
};

// A bounded single-producer single-consumer queue of trivially copyable items. push() fails
// (returns false) when full: the producer counts what it dropped.
template <class T, std::size_t N>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 2 && (N & (N - 1)) == 0, "N must be a power of two");

 public:
  bool push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= N) return false;
    items_[head & (N - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  bool pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = items_[tail & (N - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

 private:
  std::array<T, N> items_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

// One writer, any number of readers, never blocking the writer: a sequence lock over a
// trivially copyable value. The writer may be the real-time loop; readers (which retry, and
// yield while a write is in progress) must not be. The value is stored as relaxed atomic words (no data race in the
// C++ memory model); readers retry while a write is in progress.
template <class T>
class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  SeqLock() {
    for (auto& w : words_) w.store(0, std::memory_order_relaxed);
  }

  void store(const T& value) noexcept {
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  T load() const noexcept {
    std::uint64_t buf[kWords];
    for (;;) {
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 & 1U) {
        std::this_thread::yield();  // readers are never the real-time thread
        continue;
      }
      for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s1) break;
    }
    T out;
    std::memcpy(&out, buf, sizeof(T));
    return out;
  }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_;
};

}  // namespace hexnav::executive::adapter
