#include "hexnav/bridge/recorder.hpp"

#include <chrono>

#include "hexnav/dds/topics.hpp"

namespace hexnav::bridge {

std::uint64_t MissionClock::log_time(const TapSample& s) {
  if (s.valid && s.topic == dds::TopicTraits<hexnav_msg_VehicleState>::name) {
    const auto* v = static_cast<const hexnav_msg_VehicleState*>(s.sample);
    if (v->stamp_ns > now_ns_) now_ns_ = v->stamp_ns;
    return v->stamp_ns > 0 ? static_cast<std::uint64_t>(v->stamp_ns) : 0;
  }
  if (s.valid && s.topic == dds::TopicTraits<hexnav_msg_SimClock>::name) {
    const auto* c = static_cast<const hexnav_msg_SimClock*>(s.sample);
    if (c->stamp_ns > now_ns_) now_ns_ = c->stamp_ns;
    return c->stamp_ns > 0 ? static_cast<std::uint64_t>(c->stamp_ns) : 0;
  }
  return static_cast<std::uint64_t>(now_ns_);
}

bool StateRepeats::repeat(const TapSample& s) {
  if (!s.valid || s.topic != dds::TopicTraits<hexnav_msg_VehicleState>::name) return false;
  const auto* v = static_cast<const hexnav_msg_VehicleState*>(s.sample);
  const auto [it, first] = last_seq_.try_emplace(v->vehicle_id, v->seq);
  if (!first && it->second == v->seq) {
    ++count_;
    return true;
  }
  it->second = v->seq;
  return false;
}

std::uint64_t publish_time(const TapSample& s, std::uint64_t log_time_ns) {
  return s.source_time_ns > 0 ? static_cast<std::uint64_t>(s.source_time_ns) : log_time_ns;
}

Result<std::unique_ptr<MissionRecorder>> MissionRecorder::start(dds_domainid_t domain, const std::filesystem::path& path,
                                                                const dds::Credentials* credentials) {
  auto rec = mcap::TopicRecording::open(path);
  if (!rec) return rec.error();
  std::unique_ptr<MissionRecorder> r(new MissionRecorder());
  r->recording_.emplace(std::move(*rec));
  try {
    r->participant_ = std::make_unique<dds::Participant>(domain, credentials);
    r->tap_ = std::make_unique<TopicTap>(*r->participant_);
  } catch (const std::exception& e) {
    return Error{path.string(), std::string("cannot record: ") + e.what()};
  }
  if (r->tap_->readers().empty()) return Error{path.string(), "cannot record: no hexnav topic may be read"};
  r->thread_ = std::thread([p = r.get()] { p->run(); });
  return r;
}

void MissionRecorder::run() {
  while (!stop_.load()) {
    tap_->poll(DDS_MSECS(200), [&](const TapSample& s) {
      if (!s.valid || repeats_.repeat(s)) return;
      const std::uint64_t t = clock_.log_time(s);
      if (recording_->write(s.topic, t, publish_time(s, t), s.cdr)) messages_.fetch_add(1);
      if (s.topic == dds::TopicTraits<hexnav_msg_SimClock>::name &&
          static_cast<const hexnav_msg_SimClock*>(s.sample)->state == hexnav_msg_SIM_FINISHED)
        finished_seen_.store(true);
    });
  }
}

Result<bool> MissionRecorder::finish(double drain_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(drain_s);
  while (!finished_seen_.load() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // One more pass after the finish, for what came with it.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  stop_.store(true);
  tap_->wake();
  if (thread_.joinable()) thread_.join();
  return recording_->close();
}

MissionRecorder::~MissionRecorder() {
  stop_.store(true);
  if (tap_) tap_->wake();
  if (thread_.joinable()) thread_.join();
}

}  // namespace hexnav::bridge
