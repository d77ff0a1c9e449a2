#include "hexnav/executive/adapter/outbox.hpp"

namespace hexnav::executive::adapter {

Outbox::Outbox()
    : status_scratch_(std::make_unique<StatusOut>()),
      replan_scratch_(std::make_unique<ReplanOut>()),
      replan_copy_(std::make_unique<ReplanOut>()) {}

void Outbox::ReplanOut::point_avoid() noexcept {
  msg.avoid._buffer = avoid;
  msg.avoid._maximum = static_cast<std::uint32_t>(kMaxThreats);
  msg.avoid._release = false;
}

void Outbox::post_status() noexcept {
  status_scratch_->serial = ++status_serial_;
  status_out_.store(*status_scratch_);
  wake();
}

hexnav_msg_ReplanRequest& Outbox::replan() noexcept {
  replan_scratch_->point_avoid();
  return replan_scratch_->msg;
}

void Outbox::post_replan() noexcept {
  ReplanOut& rq = *replan_scratch_;
  rq.msg.avoid._buffer = nullptr;  // the publisher points it at its own copy
  rq.serial = ++replan_serial_;
  replan_out_.store(rq);
  wake();
}

std::uint32_t Outbox::wait(std::uint32_t seen) const noexcept {
  posted_.wait(seen, std::memory_order_acquire);
  return posted_.load(std::memory_order_acquire);
}

void Outbox::wake() noexcept {
  posted_.fetch_add(1, std::memory_order_release);
  posted_.notify_one();
}

}  // namespace hexnav::executive::adapter
