#pragma once

// What the role tests (ground_station_test, vehicle_test, sensors_test) share: a domain of their
// own on loopback, the simulator's topics on it, a peer participant playing the other side, and
// waiting on an observable with a deadline (a WaitSet, never a sleep).

#include <chrono>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/hil/topics.hpp"

namespace hexnav::hil::test {

// Waits on ws until done() holds or `within` has passed; true when done() held. done() takes
// what it needs (it runs once more after every wake-up).
template <class Done>
bool eventually(dds::WaitSet& ws, Done done, std::chrono::milliseconds within = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    ws.wait(DDS_MSECS(20));
  }
  return true;
}

// The simulator's side (topics) and a peer's (the same eight topics on another participant).
struct Sides {
  explicit Sides(int domain_id) : domain(domain_id, dds::loopback_config_xml()), sim(domain_id), peer(domain_id) {}
  dds::Domain domain;
  SimTopics sim;
  SimTopics peer;
};

}  // namespace hexnav::hil::test
