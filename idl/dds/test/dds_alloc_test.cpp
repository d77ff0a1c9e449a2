// What the executive's loop does with DDS each tick, counted: taking fixed-size samples and a
// path into reserved buffers must not allocate in hexnav's code or Cyclone's take path.
// Writes are measured and reported (Cyclone builds a serialised sample per write).
#include <catch2/catch.hpp>

#include <chrono>

#include "alloc_counter.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"

using namespace hexnav::dds;
using hexnav::test::count_allocations;

TEST_CASE("taking state samples and a reserved path allocates nothing", "[dds][alloc]") {
  Domain domain(180, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_VehicleState> ts(p, profile::vehicle_state());
  Writer<hexnav_msg_VehicleState> ws(p, ts, profile::vehicle_state());
  Reader<hexnav_msg_VehicleState> rs(p, ts, profile::vehicle_state());
  Topic<hexnav_msg_GlobalPath> tp(p, profile::global_path());
  Writer<hexnav_msg_GlobalPath> wp(p, tp, profile::global_path());
  Reader<hexnav_msg_GlobalPath> rp(p, tp, profile::global_path());
  REQUIRE(ws.wait_for_readers(1, DDS_SECS(5)));
  REQUIRE(wp.wait_for_readers(1, DDS_SECS(5)));
  reserve(rp.latest_buffer()->key_nodes_m, 512);
  reserve(rp.scratch_buffer()->key_nodes_m, 512);
  reserve(rp.latest_buffer()->cells, 4096);
  reserve(rp.scratch_buffer()->cells, 4096);
  reserve(rp.latest_buffer()->key_node_cells, 512);
  reserve(rp.scratch_buffer()->key_node_cells, 512);

  Sample<hexnav_msg_GlobalPath> path;
  reserve(path->key_nodes_m, 40);
  reserve(path->cells, 300);
  path->key_nodes_m._length = 40;
  path->cells._length = 300;
  WaitSet waits(p);
  waits.attach(rs.data_condition(), 1);
  waits.attach(rp.data_condition(), 2);
  const auto both_waiting = [&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    do {
      dds_attach_t tokens[2] = {0, 0};
      if (waits.wait(DDS_MSECS(100), tokens, 2) == 2) return true;
    } while (std::chrono::steady_clock::now() < deadline);
    return false;
  };

  hexnav_msg_VehicleState s{};
  s.vehicle_id = 1;
  for (int round = 0; round < 20; ++round) {
    s.seq = static_cast<uint64_t>(round + 1);
    path->plan_id = static_cast<uint32_t>(round + 1);
    REQUIRE(ws.write(s) == DDS_RETCODE_OK);
    REQUIRE(wp.write(*path) == DDS_RETCODE_OK);
    // Both samples are waiting (their readers' data conditions triggered) before the takes are
    // counted: what is measured is a take that finds data, never one that finds nothing.
    REQUIRE(both_waiting());
    dds_return_t got_s = 0, got_p = 0;
    const auto n = count_allocations([&] {
      got_s = rs.take_latest();
      got_p = rp.take_latest();
    });
    INFO("round " << round << ": " << n.news << " new, " << n.mallocs << " malloc");
    CHECK(got_s == 1);
    CHECK(got_p == 1);
    if (round > 0) CHECK(n.total() == 0);  // the first take may warm Cyclone's per-thread state
  }
  CHECK(rp.latest().plan_id == 20);
  CHECK(rp.latest().cells._length == 300);

  const auto w = count_allocations([&] {
    for (int i = 0; i < 100; ++i) ws.write(s);
  });
  WARN("Cyclone allocations per VehicleState write: " << static_cast<double>(w.total()) / 100.0);
}
