#include "hexnav/bridge/tap.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <cstring>
#include <stdexcept>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/qos.hpp"
#include "hexnav/dds/topics.hpp"

namespace hexnav::bridge {

namespace {

struct TopicDef {
  const char* name;
  const dds_topic_descriptor_t* desc;
  dds::Qos (*qos)();
  // Per vehicle / per source when secured (docs/security.md#vehicles-are-separated): the partition
  // prefix its writers must be in, and the sample's vehicle_id / source_id (null: not partitioned).
  std::uint32_t (*speaks_for)(const void* sample) = nullptr;
  dds::WriterPartitions::Prefix prefix = dds::WriterPartitions::Prefix::vehicle;
};

dds::Qos velocity_command_qos() { return dds::profile::velocity_command(); }

template <class T>
TopicDef def(dds::Qos (*q)()) {
  return {dds::TopicTraits<T>::name, dds::TopicTraits<T>::descriptor(), q};
}
template <class T>
TopicDef per_vehicle(dds::Qos (*q)()) {
  TopicDef d = def<T>(q);
  d.speaks_for = [](const void* s) { return static_cast<const T*>(s)->vehicle_id; };
  return d;
}
TopicDef per_source() {
  TopicDef d = def<hexnav_msg_ThreatReport>(&dds::profile::threat_report);
  d.speaks_for = [](const void* s) { return static_cast<const hexnav_msg_ThreatReport*>(s)->source_id; };
  d.prefix = dds::WriterPartitions::Prefix::source;
  return d;
}

const std::vector<TopicDef>& all_topics() {
  static const std::vector<TopicDef> v = {
      def<hexnav_msg_MissionRequest>(&dds::profile::mission_request),
      def<hexnav_msg_GlobalPath>(&dds::profile::global_path),
      per_vehicle<hexnav_msg_ReplanRequest>(&dds::profile::replan_request),
      per_source(),
      per_vehicle<hexnav_msg_VehicleState>(&dds::profile::vehicle_state),
      per_vehicle<hexnav_msg_VelocityCommand>(&velocity_command_qos),
      def<hexnav_msg_SimClock>(&dds::profile::sim_clock),
      per_vehicle<hexnav_msg_ExecutiveStatus>(&dds::profile::executive_status),
      def<hexnav_msg_PlannerStatus>(&dds::profile::planner_status),
      def<hexnav_msg_FlightCommand>(&dds::profile::flight_command),
  };
  return v;
}

}  // namespace

struct TopicTap::Impl {
  struct Endpoint {
    const TopicDef* def;
    dds_entity_t topic = 0, reader = 0, cond = 0;
    void* sample = nullptr;  // decoded into, reused
    const ddsi_sertype* type = nullptr;  // the reader's, from its first valid sample
    std::unique_ptr<dds::WriterPartitions> writers{};  // secured, per-vehicle topics: whom each writer speaks for
  };
  dds_entity_t waitset = 0, guard = 0;
  // Secured, the vehicles' and threat sources' topics are written in partitions v<N> / src<N>
  // (docs/security.md#vehicles-are-separated): their readers go in a subscriber of every
  // partition ("*"); plain, none is made and every reader is the participant's.
  dds::Entity any_partition;
  std::vector<Endpoint> eps;
  std::string buf;
  bool secured = false;
  unsigned long long forged = 0;
  ~Impl() {
    for (Endpoint& e : eps) {
      if (e.sample != nullptr) {
        dds_sample_free(e.sample, e.def->desc, DDS_FREE_ALL);
      }
      if (e.reader > 0) dds_delete(e.reader);
      if (e.topic > 0) dds_delete(e.topic);
    }
    if (guard > 0) dds_delete(guard);
    if (waitset > 0) dds_delete(waitset);
  }
};

TopicTap::TopicTap(const dds::Participant& p, const std::vector<std::string>& topics) : impl_(std::make_unique<Impl>()) {
  impl_->waitset = dds_create_waitset(p.handle());
  impl_->guard = dds_create_guardcondition(p.handle());
  if (impl_->waitset < 0 || impl_->guard < 0) throw dds::DdsError("topic tap: cannot create a waitset", impl_->waitset < 0 ? impl_->waitset : impl_->guard);
  dds_waitset_attach(impl_->waitset, impl_->guard, 0);
  impl_->secured = p.secured();
  // Secured, the per-vehicle topics are in their vehicles' partitions; plain, a fleet's clocks and
  // lockstep states are (dds::fleet_clock_partition, fleet_state_partition): those readers are in
  // every partition, the default one included.
  impl_->any_partition = dds::partition_group(p, false, "*");
  for (const TopicDef& d : all_topics()) {
    bool wanted = topics.empty();
    for (const auto& t : topics) wanted = wanted || t == d.name;
    if (!wanted) continue;
    Impl::Endpoint e{&d};
    const dds::Qos topic_qos = d.qos();
    e.topic = dds_create_topic(p.handle(), d.desc, d.name, topic_qos.get(), nullptr);
    if (e.topic < 0) {
      skipped_.push_back(std::string(d.name) + ": " + dds_strretcode(e.topic));
      continue;
    }
    dds::Qos rq = d.qos();
    rq.keep_all();
    // A lockstep fleet's states are written best effort (sim/hil vehicle.hpp): a reliable reader
    // would not match them.
    if (std::string_view(d.name) == "hexnav/vehicle_state") rq.best_effort();
    const bool per_vehicle = d.speaks_for != nullptr;
    // Plain, every topic but a fleet's clocks and lockstep states is in the default partition
    // (read there, as before; dds::fleet_clock_partition, dds::fleet_state_partition).
    const bool partitioned =
        impl_->secured ? per_vehicle : std::string_view(d.name) == "hexnav/sim_clock" || std::string_view(d.name) == "hexnav/vehicle_state";
    // Secured, a per-vehicle topic's writers are resolved as they match (the table's listener).
    dds_listener_t* l = nullptr;
    if (per_vehicle && impl_->secured) {
      e.writers = std::make_unique<dds::WriterPartitions>();
      l = e.writers->make_listener();
    }
    e.reader = dds_create_reader(partitioned && impl_->any_partition.handle() > 0 ? impl_->any_partition.handle() : p.handle(),
                                 e.topic, rq.get(), l);
    if (l != nullptr) dds_delete_listener(l);
    if (e.reader < 0) {
      skipped_.push_back(std::string(d.name) + ": " + dds_strretcode(e.reader));
      dds_delete(e.topic);
      continue;
    }
    e.cond = dds_create_readcondition(e.reader, DDS_ANY_STATE);
    dds_waitset_attach(impl_->waitset, e.cond, static_cast<dds_attach_t>(impl_->eps.size() + 1));
    e.sample = dds_alloc(d.desc->m_size);
    std::memset(e.sample, 0, d.desc->m_size);
    readers_.emplace_back(d.name);
    impl_->eps.push_back(std::move(e));
  }
}

TopicTap::~TopicTap() = default;

unsigned long long TopicTap::forged() const { return impl_->forged; }

void TopicTap::wake() { dds_set_guardcondition(impl_->guard, true); }

int TopicTap::poll(dds_duration_t timeout, const std::function<void(const TapSample&)>& f) {
  dds_waitset_wait(impl_->waitset, nullptr, 0, timeout);
  dds_set_guardcondition(impl_->guard, false);
  int total = 0;
  for (Impl::Endpoint& e : impl_->eps) {
    for (;;) {
      ddsi_serdata* sd[16];
      dds_sample_info_t info[16];
      const dds_return_t n = dds_takecdr(e.reader, sd, 16, info, DDS_ANY_STATE);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        const std::uint32_t size = ddsi_serdata_size(sd[i]);
        impl_->buf.resize(size);
        ddsi_serdata_to_ser(sd[i], 0, size, impl_->buf.data());
        // Decoded from the same serialised form (keys only for a not-alive notice).
        dds_sample_free(e.sample, e.def->desc, DDS_FREE_CONTENTS);
        std::memset(e.sample, 0, e.def->desc->m_size);
        // A not-alive notice comes as the instance's untyped key serdata (no type of its own):
        // decoded with the reader's type, learnt from its first valid sample.
        bool decoded = false;
        if (info[i].valid_data) {
          if (e.type == nullptr) e.type = sd[i]->type;
          decoded = ddsi_serdata_to_sample(sd[i], e.sample, nullptr, nullptr);
        } else if (e.type != nullptr) {
          decoded = ddsi_serdata_untyped_to_sample(e.type, sd[i], e.sample, nullptr, nullptr);
        }
        // Secured: a sample whose vehicle_id / source_id names a partition its writer is not in
        // is a forgery (another role's key speaking for that vehicle): dropped and counted. A
        // writer-gone notice is the reader's own.
        if (decoded && e.writers != nullptr &&
            !e.writers->writer_in(info[i], e.def->prefix, e.def->speaks_for(e.sample))) {
          ++impl_->forged;
          decoded = false;
        }
        if (decoded) {
          const TapSample s{e.def->name, impl_->buf, e.sample, info[i].valid_data,
                            info[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED, info[i].source_timestamp};
          f(s);
        }
        ddsi_serdata_unref(sd[i]);
        ++total;
      }
      if (n < 16) break;
    }
  }
  return total;
}

}  // namespace hexnav::bridge
