#pragma once

// The bridge's fan-out (docs/bridge.md#clients): the advertised channels, what is latched for a
// late subscriber (the map, the threats now active, each vehicle's path, pose and trail, each
// durable topic's current samples), and per client its subscriptions and a bounded queue of
// frames. publish() is called by the DDS thread and never blocks on a client: a full queue drops
// its oldest frame (counted per client). The network side drains the queues (take()), woken by
// the client's notify callback once per batch. Thread-safe; no I/O, no DDS.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/bridge/protocol.hpp"
#include "hexnav/common/result.hpp"

namespace hexnav::bridge {

class Hub;

class Client {
 public:
  Client(std::uint64_t id, std::size_t capacity, std::function<void()> notify)
      : id_(id), capacity_(capacity), notify_(std::move(notify)) {}
  std::uint64_t id() const { return id_; }
  // Frames waiting to be sent, oldest first (moves them out); the next push notifies again.
  std::vector<std::shared_ptr<const std::string>> take();
  std::uint64_t dropped() const { return dropped_.load(); }
  std::uint64_t sent() const { return queued_.load(); }

 private:
  friend class Hub;
  void push(std::shared_ptr<const std::string> frame);
  std::uint64_t id_;
  std::size_t capacity_;
  std::function<void()> notify_;
  std::mutex m_;
  std::deque<std::shared_ptr<const std::string>> q_;
  bool notified_ = false;
  std::map<std::uint32_t, std::uint32_t> subs_;  // subscription id -> channel id (under Hub's lock)
  std::atomic<std::uint64_t> dropped_{0}, queued_{0};
};

class Hub {
 public:
  explicit Hub(std::vector<ChannelInfo> channels) : channels_(std::move(channels)) {}
  const std::vector<ChannelInfo>& channels() const { return channels_; }
  std::optional<std::uint32_t> channel_id(std::string_view topic) const;

  std::shared_ptr<Client> connect(std::size_t capacity, std::function<void()> notify);
  void disconnect(const std::shared_ptr<Client>& c);
  // Subscribes; the channel's latched messages go to the client at once. An Error ("subscribe:
  // ...") for an unknown channel (not_found) or a subscription id already in use.
  Result<void> subscribe(const std::shared_ptr<Client>& c, std::uint32_t sub_id, std::uint32_t channel);
  // An Error ("unsubscribe: ...", not_found) for a subscription id the client does not have.
  Result<void> unsubscribe(const std::shared_ptr<Client>& c, std::uint32_t sub_id);

  // A message on `channel` at t_ns to every subscriber. latch_key: also keep it as that key's
  // latest for late subscribers; unlatch_key: forget that key's (a withdrawn threat).
  void publish(std::uint32_t channel, std::uint64_t t_ns, std::string payload, const std::string* latch_key = nullptr,
               const std::string* unlatch_key = nullptr);
  // Forgets `key`'s latched message on `channel` (a disposed instance); sends nothing.
  void unlatch(std::uint32_t channel, const std::string& key);
  // A time frame (opcode 0x02) to every client.
  void publish_time(std::uint64_t t_ns);

  std::size_t clients() const;
  std::uint64_t dropped_total() const;  // over all clients, present and gone
  std::uint64_t published() const { return published_.load(); }

 private:
  struct Latched {
    std::uint64_t t_ns;
    std::shared_ptr<const std::string> payload;
  };
  std::vector<ChannelInfo> channels_;
  mutable std::mutex m_;
  std::map<std::uint64_t, std::shared_ptr<Client>> clients_;
  std::map<std::uint32_t, std::map<std::string, Latched>> latched_;
  std::uint64_t next_client_ = 1;
  std::uint64_t dropped_gone_ = 0;
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace hexnav::bridge
