#include "hexnav/bridge/hub.hpp"

namespace hexnav::bridge {

void Client::push(std::shared_ptr<const std::string> frame) {
  bool notify = false;
  {
    std::lock_guard<std::mutex> l(m_);
    if (q_.size() >= capacity_) {
      q_.pop_front();
      dropped_.fetch_add(1);
    }
    q_.push_back(std::move(frame));
    queued_.fetch_add(1);
    if (!notified_) notify = notified_ = true;
  }
  if (notify && notify_) notify_();
}

std::vector<std::shared_ptr<const std::string>> Client::take() {
  std::lock_guard<std::mutex> l(m_);
  std::vector<std::shared_ptr<const std::string>> out(std::make_move_iterator(q_.begin()), std::make_move_iterator(q_.end()));
  q_.clear();
  notified_ = false;
  return out;
}

std::optional<std::uint32_t> Hub::channel_id(std::string_view topic) const {
  for (const ChannelInfo& c : channels_)
    if (c.topic == topic) return c.id;
  return std::nullopt;
}

std::shared_ptr<Client> Hub::connect(std::size_t capacity, std::function<void()> notify) {
  std::lock_guard<std::mutex> l(m_);
  auto c = std::make_shared<Client>(next_client_++, capacity, std::move(notify));
  clients_[c->id()] = c;
  return c;
}

void Hub::disconnect(const std::shared_ptr<Client>& c) {
  std::lock_guard<std::mutex> l(m_);
  if (clients_.erase(c->id()) > 0) dropped_gone_ += c->dropped();
}

Result<void> Hub::subscribe(const std::shared_ptr<Client>& c, std::uint32_t sub_id, std::uint32_t channel) {
  std::lock_guard<std::mutex> l(m_);
  bool known = false;
  for (const ChannelInfo& ch : channels_) known = known || ch.id == channel;
  if (!known) return Error{"subscribe", "no channel " + std::to_string(channel), ErrorKind::not_found};
  if (c->subs_.count(sub_id) > 0) return Error{"subscribe", "subscription id " + std::to_string(sub_id) + " is in use"};
  c->subs_[sub_id] = channel;
  if (const auto it = latched_.find(channel); it != latched_.end())
    for (const auto& [key, m] : it->second) c->push(std::make_shared<const std::string>(message_frame(sub_id, m.t_ns, *m.payload)));
  return {};
}

Result<void> Hub::unsubscribe(const std::shared_ptr<Client>& c, std::uint32_t sub_id) {
  std::lock_guard<std::mutex> l(m_);
  if (c->subs_.erase(sub_id) == 0) return Error{"unsubscribe", "no subscription " + std::to_string(sub_id), ErrorKind::not_found};
  return {};
}

void Hub::publish(std::uint32_t channel, std::uint64_t t_ns, std::string payload, const std::string* latch_key,
                  const std::string* unlatch_key) {
  auto shared = std::make_shared<const std::string>(std::move(payload));
  std::lock_guard<std::mutex> l(m_);
  published_.fetch_add(1);
  if (latch_key != nullptr) latched_[channel][*latch_key] = {t_ns, shared};
  if (unlatch_key != nullptr) {
    if (const auto it = latched_.find(channel); it != latched_.end()) it->second.erase(*unlatch_key);
  }
  for (const auto& [id, c] : clients_)
    for (const auto& [sub, ch] : c->subs_)
      if (ch == channel) c->push(std::make_shared<const std::string>(message_frame(sub, t_ns, *shared)));
}

void Hub::unlatch(std::uint32_t channel, const std::string& key) {
  std::lock_guard<std::mutex> l(m_);
  if (const auto it = latched_.find(channel); it != latched_.end()) it->second.erase(key);
}

void Hub::publish_time(std::uint64_t t_ns) {
  auto f = std::make_shared<const std::string>(time_frame(t_ns));
  std::lock_guard<std::mutex> l(m_);
  for (const auto& [id, c] : clients_) c->push(f);
}

std::size_t Hub::clients() const {
  std::lock_guard<std::mutex> l(m_);
  return clients_.size();
}

std::uint64_t Hub::dropped_total() const {
  std::lock_guard<std::mutex> l(m_);
  std::uint64_t n = dropped_gone_;
  for (const auto& [id, c] : clients_) n += c->dropped();
  return n;
}

}  // namespace hexnav::bridge
