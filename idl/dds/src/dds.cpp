#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <dds/ddsc/dds_statistics.h>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/entity.hpp"
#include "hexnav/dds/qos.hpp"
#include "hexnav/dds/security.hpp"

namespace hexnav::dds {

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

Domain::Domain(dds_domainid_t id, const std::string& xml_config)
    : Entity(check(dds_create_domain(id, xml_config.c_str()), "dds_create_domain")), id_(id) {}

namespace {

// The participant QoS of DDS Security: Cyclone's builtin plugins (shipped in libddsc0debian)
// and the role's files (docs/security.md).
dds_entity_t create_participant(dds_domainid_t domain, const Credentials* c) {
  if (c == nullptr) return check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
  dds_qos_t* qos = dds_create_qos();
  const auto file = [](const std::filesystem::path& p) { return "file:" + p.string(); };
  dds_qset_prop(qos, "dds.sec.auth.library.path", "dds_security_auth");
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.crypto.library.path", "dds_security_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", "dds_security_ac");
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file(c->identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file(c->identity).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file(c->private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file(c->permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file(c->governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file(c->permissions).c_str());
  if (c->crl) dds_qset_prop(qos, "org.eclipse.cyclonedds.sec.auth.crl", file(*c->crl).c_str());
  const dds_entity_t p = dds_create_participant(domain, qos, nullptr);
  dds_delete_qos(qos);
  return check(p, "dds_create_participant (secured)");
}

}  // namespace

Participant::Participant(dds_domainid_t domain)
    : Entity(create_participant(domain, credentials_in_use() ? &*credentials_in_use() : nullptr)),
      secured_(credentials_in_use().has_value()) {}

Participant::Participant(dds_domainid_t domain, const Credentials* credentials)
    : Entity(create_participant(domain, credentials)), secured_(credentials != nullptr) {}

GuardCondition::GuardCondition(const Participant& p)
    : Entity(check(dds_create_guardcondition(p.handle()), "dds_create_guardcondition")) {}

bool GuardCondition::triggered() const noexcept {
  bool t = false;
  dds_read_guardcondition(handle(), &t);
  return t;
}

WaitSet::WaitSet(const Participant& p) : Entity(check(dds_create_waitset(p.handle()), "dds_create_waitset")) {}

void WaitSet::attach(dds_entity_t condition, dds_attach_t token) {
  check(dds_waitset_attach(handle(), condition, token), "dds_waitset_attach");
}

dds_return_t matched_publications(dds_entity_t reader) noexcept {
  dds_subscription_matched_status_t st;
  const dds_return_t rc = dds_get_subscription_matched_status(reader, &st);
  return rc < 0 ? rc : static_cast<dds_return_t>(st.current_count);
}

dds_return_t matched_subscriptions(dds_entity_t writer) noexcept {
  dds_publication_matched_status_t st;
  const dds_return_t rc = dds_get_publication_matched_status(writer, &st);
  return rc < 0 ? rc : static_cast<dds_return_t>(st.current_count);
}

bool wait_matched(dds_entity_t endpoint, bool is_writer, int n, dds_duration_t timeout) noexcept {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout);
  for (;;) {
    const dds_return_t m = is_writer ? matched_subscriptions(endpoint) : matched_publications(endpoint);
    if (m >= n) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

long long writer_rexmit_bytes(dds_entity_t writer) noexcept {
  dds_statistics* st = dds_create_statistics(writer);
  if (st == nullptr) return -1;
  long long bytes = -1;
  if (dds_refresh_statistics(st) == DDS_RETCODE_OK) {
    if (const dds_stat_keyvalue* kv = dds_lookup_statistic(st, "rexmit_bytes"); kv != nullptr && kv->kind == DDS_STAT_KIND_UINT64)
      bytes = static_cast<long long>(kv->u.u64);
  }
  dds_delete_statistics(st);
  return bytes;
}

Qos::Qos() : q_(dds_create_qos()) {}
Qos::~Qos() {
  if (q_) dds_delete_qos(q_);
}
Qos::Qos(const Qos& o) : q_(dds_create_qos()) { dds_copy_qos(q_, o.q_); }
Qos& Qos::operator=(const Qos& o) {
  if (this != &o) dds_copy_qos(q_, o.q_);
  return *this;
}
Qos::Qos(Qos&& o) noexcept : q_(std::exchange(o.q_, nullptr)) {}
Qos& Qos::operator=(Qos&& o) noexcept {
  if (this != &o) {
    if (q_) dds_delete_qos(q_);
    q_ = std::exchange(o.q_, nullptr);
  }
  return *this;
}

Qos& Qos::reliable(dds_duration_t max_blocking) {
  dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, max_blocking);
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::volatile_durability() {
  dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::transient_local() {
  dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::keep_last(int depth) {
  dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::keep_all() {
  dds_qset_history(q_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::deadline(dds_duration_t period) {
  dds_qset_deadline(q_, period);
  return *this;
}
Qos& Qos::liveliness_automatic(dds_duration_t lease) {
  dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, lease);
  return *this;
}
Qos& Qos::durability_history(int depth) {
  dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::autodispose(bool on) {
  dds_qset_writer_data_lifecycle(q_, on);
  return *this;
}
Qos& Qos::partitions(const std::vector<std::string>& names) {
  std::vector<const char*> p;
  for (const std::string& n : names) p.push_back(n.c_str());
  dds_qset_partition(q_, static_cast<uint32_t>(p.size()), p.data());
  return *this;
}
Qos& Qos::partition(const char* name) {
  dds_qset_partition1(q_, name);
  return *this;
}

namespace profile {
// Durable state (the mission, its path, the latest replan request, the threats, statuses):
// reliable, transient-local, the last sample per instance, so late joiners and restarted
// services get the current picture. Streams (state, command, clock): reliable, volatile, last
// sample: a new one always supersedes the old, and lockstep must not lose a tick.
// A service that stops (cleanly or not) leaves its durable state as it was: no autodispose, so a
// clean stop and a crash look the same to readers ("no writers"), and the vehicle keeps its path.
Qos mission_request() { return Qos().reliable().transient_local().keep_last(1).autodispose(false); }
Qos global_path() { return Qos().reliable().transient_local().keep_last(1).autodispose(false); }
Qos replan_request() { return Qos().reliable().transient_local().keep_last(1).autodispose(false); }
Qos threat_report() { return Qos().reliable().transient_local().keep_last(1); }
Qos vehicle_state() { return Qos().reliable().volatile_durability().keep_last(1); }
Qos velocity_command(dds_duration_t deadline) {
  Qos q = Qos().reliable().volatile_durability().keep_last(1);
  if (deadline != DDS_INFINITY) q.deadline(deadline);
  return q;
}
Qos executive_status() {
  return Qos().reliable().transient_local().keep_last(1).liveliness_automatic(kExecutiveLease).autodispose(false);
}
Qos planner_status() {
  return Qos().reliable().transient_local().keep_last(1).liveliness_automatic(kPlannerLease).autodispose(false);
}
Qos sim_clock() { return Qos().reliable().volatile_durability().keep_last(1); }
Qos lockstep_reader(Qos stream) {
  stream.best_effort();
  return stream;
}
// Commands are events, not state: volatile (a restarted executive does not replay an old ABORT),
// a few deep so that HOLD then RESUME written at once both arrive.
Qos flight_command() { return Qos().reliable().volatile_durability().keep_last(8); }
}  // namespace profile

}  // namespace hexnav::dds

namespace hexnav::dds {

Entity partition_group(const Participant& p, bool publisher, const std::string& partition) {
  if (partition.empty()) return Entity();
  Qos q;
  q.partition(partition.c_str());
  return Entity(publisher ? check(dds_create_publisher(p.handle(), q.get(), nullptr), "publisher")
                          : check(dds_create_subscriber(p.handle(), q.get(), nullptr), "subscriber"));
}

std::string vehicle_partition(std::uint32_t vehicle_id) {
  return credentials_in_use() ? "v" + std::to_string(vehicle_id) : std::string();
}
std::string source_partition(std::uint32_t source_id) {
  return credentials_in_use() ? "src" + std::to_string(source_id) : std::string();
}
std::string any_partition() { return credentials_in_use() ? std::string("*") : std::string(); }
std::string fleet_clock_partition(std::uint32_t vehicle_id) {
  return credentials_in_use() ? std::string() : "v" + std::to_string(vehicle_id);
}
std::vector<std::string> clock_reader_partitions(std::uint32_t vehicle_id) {
  if (credentials_in_use()) return {};
  return {std::string(), "v" + std::to_string(vehicle_id)};
}
std::string fleet_state_partition(std::uint32_t vehicle_id) { return "v" + std::to_string(vehicle_id); }
std::vector<std::string> lockstep_state_partitions(std::uint32_t vehicle_id) {
  if (credentials_in_use()) return {"v" + std::to_string(vehicle_id)};
  return {std::string(), "v" + std::to_string(vehicle_id)};
}

Entity partition_group(const Participant& p, bool publisher, const std::vector<std::string>& partitions) {
  if (partitions.empty()) return Entity();
  Qos q;
  q.partitions(partitions);
  return Entity(publisher ? check(dds_create_publisher(p.handle(), q.get(), nullptr), "publisher")
                          : check(dds_create_subscriber(p.handle(), q.get(), nullptr), "subscriber"));
}

std::uint64_t WriterPartitions::encode(const char* name) noexcept {
  std::uint64_t prefix = 0;
  const char* digits = nullptr;
  if (name[0] == 'v') {
    prefix = static_cast<std::uint64_t>(Prefix::vehicle);
    digits = name + 1;
  } else if (std::strncmp(name, "src", 3) == 0) {
    prefix = static_cast<std::uint64_t>(Prefix::source);
    digits = name + 3;
  } else {
    return 0;
  }
  // Decimal, no sign, no leading zero (v01 is not v1), at most 2^32 - 1.
  if (digits[0] < '0' || digits[0] > '9' || (digits[0] == '0' && digits[1] != '\0')) return 0;
  std::uint64_t id = 0;
  for (const char* c = digits; *c != '\0'; ++c) {
    if (*c < '0' || *c > '9') return 0;
    id = id * 10 + static_cast<std::uint64_t>(*c - '0');
    if (id > 0xffffffffULL) return 0;
  }
  return (prefix << 32) | id;
}

WriterPartitions::Verdict WriterPartitions::check(const dds_sample_info_t& info, Prefix prefix, std::uint32_t id) const noexcept {
  // A NOT_ALIVE_NO_WRITERS notice is the reader's own (every writer of the instance is gone): no
  // writer speaks in it, so there is nothing to check.
  if (!info.valid_data && info.instance_state == DDS_IST_NOT_ALIVE_NO_WRITERS) return Verdict::in;
  const dds_instance_handle_t writer = info.publication_handle;
  if (writer == 0) return Verdict::unknown;
  const std::uint64_t want = (static_cast<std::uint64_t>(prefix) << 32) | id;
  for (const Slot& s : slots_) {
    // A sequence lock: a slot being rewritten (odd version, or changed while read) is not this
    // writer's any more (instance handles are never reused), so a torn read is only retried once.
    for (int attempt = 0; attempt < 2; ++attempt) {
      const std::uint32_t v1 = s.version.load(std::memory_order_acquire);
      if ((v1 & 1U) != 0) break;
      if (s.writer.load(std::memory_order_relaxed) != writer) break;
      bool in = false;
      for (const auto& part : s.parts) in = in || part.load(std::memory_order_relaxed) == want;
      std::atomic_thread_fence(std::memory_order_acquire);
      if (s.version.load(std::memory_order_relaxed) == v1) return in ? Verdict::in : Verdict::not_in;
    }
  }
  return Verdict::unknown;
}

bool WriterPartitions::resolve(dds_entity_t reader, dds_instance_handle_t writer) noexcept {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer);
  if (ep == nullptr) {
    failures_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::uint64_t parts[kPartitions] = {};
  int n = 0;
  uint32_t count = 0;
  char** names = nullptr;
  if (ep->qos != nullptr && dds_qget_partition(ep->qos, &count, &names)) {
    for (uint32_t i = 0; i < count; ++i) {
      const std::uint64_t code = encode(names[i]);
      if (code != 0 && n < kPartitions) parts[n++] = code;
      dds_free(names[i]);
    }
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(ep);
  std::lock_guard lk(mutex_);
  // Its own slot when known already (matched again), else the oldest gone (or never used) one.
  Slot* slot = nullptr;
  for (Slot& s : slots_) {
    if (s.writer.load(std::memory_order_relaxed) == writer) slot = &s;
  }
  if (slot == nullptr) {
    for (Slot& s : slots_) {
      if (s.gone && (slot == nullptr || s.used < slot->used)) slot = &s;
    }
  }
  if (slot == nullptr) {
    failures_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const std::uint32_t v = slot->version.load(std::memory_order_relaxed);
  slot->version.store(v + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  slot->writer.store(writer, std::memory_order_relaxed);
  for (int i = 0; i < kPartitions; ++i) slot->parts[i].store(parts[i], std::memory_order_relaxed);
  slot->version.store(v + 2, std::memory_order_release);
  slot->gone = false;
  slot->used = ++fills_;
  lookups_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void WriterPartitions::forget(dds_instance_handle_t writer) noexcept {
  std::lock_guard lk(mutex_);
  for (Slot& s : slots_) {
    if (s.writer.load(std::memory_order_relaxed) == writer) s.gone = true;
  }
}

void WriterPartitions::on_matched(dds_entity_t reader, const dds_subscription_matched_status_t status, void* arg) {
  auto* self = static_cast<WriterPartitions*>(arg);
  (void)self->listener_calls_.load(std::memory_order_acquire);  // the table's construction happened before
  // reset_on_invoke: the change is this one event's (+1 a writer matched, -1 one left)
  if (status.current_count_change > 0) {
    self->resolve(reader, status.last_publication_handle);
  } else if (status.current_count_change < 0) {
    self->forget(status.last_publication_handle);
  }
  self->listener_calls_.fetch_add(1, std::memory_order_acq_rel);  // before the table's destruction
}

dds_listener_t* WriterPartitions::make_listener() noexcept {
  dds_listener_t* l = dds_create_listener(this);
  if (l != nullptr) dds_lset_subscription_matched_arg(l, &WriterPartitions::on_matched, this, true);
  return l;
}

}  // namespace hexnav::dds
