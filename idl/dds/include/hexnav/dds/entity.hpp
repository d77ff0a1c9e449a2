#pragma once

// A thin RAII layer over Cyclone DDS's C API (docs/dds.md#the-c-layer). Constructors throw
// DdsError: the one exception hexnav's own code keeps below main (docs/architecture.md#errors),
// because a constructor cannot return a Result and an entity object that exists must own a
// live handle; set-up happens before any loop runs and each service's main catches it. The
// operations a loop calls (write, take, wait) are noexcept and return Cyclone's return codes. Nothing here allocates per call except
// what Cyclone itself does (docs/dds.md#allocation).

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace hexnav::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Throws DdsError naming `what` when rc is negative; returns rc otherwise.
dds_return_t check(dds_return_t rc, const char* what);

// Owns one DDS entity handle and deletes it (with its children) when destroyed.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : h_(handle) {}
  ~Entity() { reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : h_(std::exchange(o.h_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, 0);
    }
    return *this;
  }

  dds_entity_t handle() const { return h_; }
  explicit operator bool() const { return h_ > 0; }
  void reset() noexcept {
    if (h_ > 0) dds_delete(h_);
    h_ = 0;
  }

 private:
  dds_entity_t h_ = 0;
};

// A domain configured in-process from XML (dds_create_domain): tests give every case its own
// domain id and a loopback config. Participants on that id created afterwards use it.
class Domain : public Entity {
 public:
  Domain(dds_domainid_t id, const std::string& xml_config);
  dds_domainid_t id() const { return id_; }

 private:
  dds_domainid_t id_;
};

struct Credentials;

class Participant : public Entity {
 public:
  // DDS_DOMAIN_DEFAULT: the domain of CYCLONEDDS_URI's config (0 when it says "any"). Secured
  // with the process's credentials when use_credentials() installed some (security.hpp).
  explicit Participant(dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  // Secured with `credentials` (nullptr: plain), whatever the process uses (tests, intruders).
  Participant(dds_domainid_t domain, const Credentials* credentials);
  // Whether it authenticates (DDS Security): its vehicles' topics are then partitioned
  // (docs/security.md#vehicles-are-separated).
  bool secured() const noexcept { return secured_; }

 private:
  bool secured_ = false;
};

// A guard condition: wakes a waitset from another thread or a signal handler (shutdown).
class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& p);
  void trigger() noexcept { dds_set_guardcondition(handle(), true); }
  void clear() noexcept { dds_set_guardcondition(handle(), false); }
  bool triggered() const noexcept;
};

class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& p);
  // Attaches a condition (a reader's data condition, a guard condition); `token` comes back
  // from wait() when it triggers.
  void attach(dds_entity_t condition, dds_attach_t token);
  void detach(dds_entity_t condition) noexcept { dds_waitset_detach(handle(), condition); }
  // Waits up to timeout; returns how many conditions triggered (0 on timeout), their tokens in
  // tokens[0..n). Negative: a Cyclone error.
  dds_return_t wait(dds_duration_t timeout, dds_attach_t* tokens, size_t capacity) noexcept {
    return dds_waitset_wait(handle(), tokens, capacity, timeout);
  }
  dds_return_t wait(dds_duration_t timeout) noexcept { return dds_waitset_wait(handle(), nullptr, 0, timeout); }
};

}  // namespace hexnav::dds
