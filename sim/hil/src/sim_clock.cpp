#include "hexnav/hil/sim_clock.hpp"

#include <cmath>

namespace hexnav::hil {

using namespace hexnav::dds;

namespace {
std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
}  // namespace

SimClockWriter::SimClockWriter(const SimTopics& t, const SimOptions& o, double period_s, const std::string& partition)
    : o_(o), period_s_(period_s), clocks_(t.participant, t.clock, profile::sim_clock(), partition) {}

void SimClockWriter::running(long k, double t, const TickNews& news) {
  write(k, t, hexnav_msg_SIM_RUNNING, news);
  ++ticks_;
}

void SimClockWriter::finished(const TickNews& news) {
  write(ticks_, static_cast<double>(ticks_) * period_s_, hexnav_msg_SIM_FINISHED, news);
}

void SimClockWriter::write(long k, double t, hexnav_msg_SimState state, const TickNews& news) {
  hexnav_msg_SimClock c{};
  c.vehicle_id = o_.vehicle_id;
  c.stamp_ns = to_ns(t);
  c.tick = static_cast<std::uint64_t>(k);
  c.period_ns = to_ns(period_s_);
  c.mode = o_.mode == ClockMode::lockstep ? hexnav_msg_CLOCK_MODE_LOCKSTEP : hexnav_msg_CLOCK_MODE_REALTIME;
  c.speed = o_.mode == ClockMode::lockstep ? 0.0 : o_.speed;
  c.state = state;
  c.mission_id = o_.mission_id;
  c.state_seq = news.state_seq;
  c.threat_generation = news.threat_generation;
  c.plan_id = news.plan_id;
  if (news.sky != nullptr) {
    sky_ = *news.sky;
  } else {
    sky_.clear();
  }
  c.sky._buffer = sky_.data();
  c.sky._length = c.sky._maximum = static_cast<std::uint32_t>(sky_.size());
  c.sky._release = false;
  clocks_.write(c);
  last_ = c;
}

void SimClockWriter::resend() {
  clocks_.write(last_);
  ++resends_;
}

void SimClockWriter::wait_for_acks(dds_duration_t timeout) const { dds_wait_for_acks(clocks_.handle(), timeout); }

}  // namespace hexnav::hil
