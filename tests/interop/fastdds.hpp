#pragma once

// A Fast DDS 2.9 peer of hexnav's services, the way a user of another vendor writes one: types
// from fastddsgen (no -typeobject), one loopback-only UDPv4 transport (docs/dds.md#interoperability).
// No Cyclone in this process.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexnav::interop {

namespace fdds = eprosima::fastdds::dds;

// What QoS a reader or writer asks for: hexnav's durable state (reliable, transient-local) or
// its streams (reliable, volatile); ROS 2's default (reliable, volatile, keep last 10).
enum class Durability { durable, stream };

class FastParticipant {
 public:
  explicit FastParticipant(int domain) {
    fdds::DomainParticipantQos q;
    q.name("hexnav-interop-fastdds");
    // Loopback only: no builtin transports (UDP on every interface, shared memory), one UDPv4
    // transport on 127.0.0.1, unicast locators only (no multicast), and the initial peer
    // 127.0.0.1 across more participant indices than Cyclone hands out (MaxAutoParticipantIndex
    // 32 in deploy/cyclonedds-loopback.xml).
    q.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    udp->maxInitialPeersRange = 40;
    q.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t lo;
    lo.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(lo, 127, 0, 0, 1);
    q.wire_protocol().builtin.initialPeersList.push_back(lo);  // port 0: every index up to the range
    q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(lo);  // port 0: the well-known one
    q.wire_protocol().default_unicast_locator_list.push_back(lo);
    // Cyclone drops endpoint discovery from a participant it has not seen announce itself, and
    // Fast DDS announces every 3 s by default (after 5 initial announcements at start): a service
    // started later than this participant would find its endpoints up to 3 s late, after a
    // lockstep mission has flown. Announce every 250 ms (40 ports on loopback, nothing to it).
    q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 250'000'000);
    q.wire_protocol().builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(10, 0);
    p_ = fdds::DomainParticipantFactory::get_instance()->create_participant(static_cast<fdds::DomainId_t>(domain), q);
    if (p_ == nullptr) throw std::runtime_error("Fast DDS: create_participant failed on domain " + std::to_string(domain));
    sub_ = p_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    pub_ = p_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (sub_ == nullptr || pub_ == nullptr) throw std::runtime_error("Fast DDS: create_subscriber/publisher failed");
  }
  ~FastParticipant() {
    p_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }
  FastParticipant(const FastParticipant&) = delete;
  FastParticipant& operator=(const FastParticipant&) = delete;

  // The topic `name` of fastddsgen's type PubSub (created once per name).
  template <class PubSub>
  fdds::Topic* topic(const std::string& name) {
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    fdds::TypeSupport ts(new PubSub());
    type_names_[name] = ts.get_type_name();
    if (ts.register_type(p_) != ReturnCode_t::RETCODE_OK) throw std::runtime_error("Fast DDS: register_type " + ts.get_type_name());
    fdds::Topic* t = p_->create_topic(name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("Fast DDS: create_topic " + name);
    topics_[name] = t;
    return t;
  }
  const std::string& type_name(const std::string& topic) const { return type_names_.at(topic); }

  fdds::DomainParticipant* get() const { return p_; }
  fdds::Subscriber* subscriber() const { return sub_; }
  fdds::Publisher* publisher() const { return pub_; }

 private:
  fdds::DomainParticipant* p_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  fdds::Publisher* pub_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, std::string> type_names_;
};

inline fdds::DataReaderQos reader_qos(Durability d, int depth = 1000) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = d == Durability::durable ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = 20 * depth;
  return q;
}

// A reader that keeps every valid sample it takes (on Fast DDS's listener thread) and counts
// not-alive notices; copies out under its lock.
template <class T, class PubSub>
class Collector : public fdds::DataReaderListener {
 public:
  Collector(FastParticipant& p, const std::string& topic, const fdds::DataReaderQos& qos) : p_(p), name_(topic) {
    r_ = p.subscriber()->create_datareader(p.topic<PubSub>(topic), qos, this);
    if (r_ == nullptr) throw std::runtime_error("Fast DDS: create_datareader " + topic);
  }
  ~Collector() override { p_.subscriber()->delete_datareader(r_); }
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  void on_data_available(fdds::DataReader* reader) override {
    T s;
    fdds::SampleInfo info;
    std::lock_guard lk(m_);
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        samples_.push_back(s);
      } else {
        ++not_alive_;
      }
    }
  }

  std::vector<T> samples() const {
    std::lock_guard lk(m_);
    return samples_;
  }
  std::size_t count() const {
    std::lock_guard lk(m_);
    return samples_.size();
  }
  std::size_t not_alive() const {
    std::lock_guard lk(m_);
    return not_alive_;
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus st;
    r_->get_subscription_matched_status(st);
    return st.current_count;
  }
  const std::string& topic() const { return name_; }
  fdds::DataReader* reader() const { return r_; }

 private:
  FastParticipant& p_;
  std::string name_;
  fdds::DataReader* r_ = nullptr;
  mutable std::mutex m_;
  std::vector<T> samples_;
  std::size_t not_alive_ = 0;
};

template <class T, class PubSub>
class FastWriter {
 public:
  FastWriter(FastParticipant& p, const std::string& topic, Durability d) : p_(p) {
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = d == Durability::durable ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    // Fast DDS heartbeats every 3 s by default, and a Cyclone reader that matched it stays
    // out of sync (delivers nothing) until the first heartbeat: a durable sample reaches a
    // late-joining Cyclone reader up to 3 s late. Heartbeat at the control period instead.
    q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
    w_ = p.publisher()->create_datawriter(p.topic<PubSub>(topic), q);
    if (w_ == nullptr) throw std::runtime_error("Fast DDS: create_datawriter " + topic);
  }
  ~FastWriter() { p_.publisher()->delete_datawriter(w_); }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;

  bool write(T& s) { return w_->write(&s); }
  // Every matched reliable reader acknowledged every sample written (within `seconds`).
  bool acknowledged(int seconds) { return w_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds, 0)) == ReturnCode_t::RETCODE_OK; }
  int matched() const {
    fdds::PublicationMatchedStatus st;
    w_->get_publication_matched_status(st);
    return st.current_count;
  }

 private:
  FastParticipant& p_;
  fdds::DataWriter* w_ = nullptr;
};

}  // namespace hexnav::interop
