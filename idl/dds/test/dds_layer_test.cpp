#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"

using namespace hexnav::dds;

namespace {
// Every case its own domain id, on loopback (docs/platform.md): parallel ctest runs stay apart.
constexpr dds_domainid_t kDomainBase = 170;
}  // namespace

TEST_CASE("a reader takes the newest state sample and counts what it took", "[dds]") {
  Domain domain(kDomainBase + 0, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_VehicleState> topic(p, profile::vehicle_state());
  Writer<hexnav_msg_VehicleState> w(p, topic, profile::vehicle_state());
  Reader<hexnav_msg_VehicleState> r(p, topic, profile::vehicle_state());
  // A witness that keeps every sample: once it has the third, all three have been delivered.
  // Cyclone hands a sample to every reader in the writing process in one pass, before write()
  // returns; the witness shows that delivery happened instead of sleeping and hoping.
  Reader<hexnav_msg_VehicleState> all(p, topic, Qos(profile::vehicle_state()).keep_all());
  REQUIRE(w.wait_for_readers(2, DDS_SECS(5)));
  CHECK(r.take_latest() == 0);
  CHECK_FALSE(r.has_latest());

  hexnav_msg_VehicleState s{};
  s.vehicle_id = 1;
  for (int i = 1; i <= 3; ++i) {
    s.seq = static_cast<uint64_t>(i);
    s.x_m = 10.0 * i;
    REQUIRE(w.write(s) == DDS_RETCODE_OK);
  }
  WaitSet ws(p);
  ws.attach(all.data_condition(), 1);
  std::vector<uint64_t> seen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while ((seen.empty() || seen.back() != 3) && std::chrono::steady_clock::now() < deadline) {
    ws.wait(DDS_MSECS(100));
    all.take_each([&](const hexnav_msg_VehicleState& x, const dds_sample_info_t& info) {
      if (info.valid_data) seen.push_back(x.seq);
    });
  }
  REQUIRE(seen == std::vector<uint64_t>{1, 2, 3});  // reliable, in order
  CHECK(r.take_latest() == 1);  // keep-last 1: only the newest was kept
  REQUIRE(r.has_latest());
  CHECK(r.latest().seq == 3);
  CHECK(r.latest().x_m == 30.0);
  CHECK(r.take_latest() == 0);  // nothing new: latest() is unchanged
  CHECK(r.latest().seq == 3);
  CHECK(r.counts().valid == 1);
  CHECK(r.counts().not_alive == 0);
}

TEST_CASE("a late-joining reader gets the durable path with its sequences", "[dds]") {
  Domain domain(kDomainBase + 1, loopback_config_xml());
  Participant pw(domain.id());
  Topic<hexnav_msg_GlobalPath> tw(pw, profile::global_path());
  Writer<hexnav_msg_GlobalPath> w(pw, tw, profile::global_path());
  Sample<hexnav_msg_GlobalPath> path;
  path->vehicle_id = 7;
  path->plan_id = 1;
  reserve(path->key_nodes_m, 3);
  path->key_nodes_m._length = 3;
  for (uint32_t i = 0; i < 3; ++i) path->key_nodes_m._buffer[i] = {1000.0 * i, -5.0 * i};
  REQUIRE(w.write(*path) == DDS_RETCODE_OK);

  Participant pr(domain.id());  // joins after the write
  Topic<hexnav_msg_GlobalPath> tr(pr, profile::global_path());
  Reader<hexnav_msg_GlobalPath> r(pr, tr, profile::global_path());
  WaitSet ws(pr);
  ws.attach(r.data_condition(), 1);
  REQUIRE(ws.wait(DDS_SECS(5)) > 0);
  REQUIRE(r.take_latest() == 1);
  CHECK(r.latest().vehicle_id == 7);
  REQUIRE(r.latest().key_nodes_m._length == 3);
  CHECK(r.latest().key_nodes_m._buffer[2].x_m == 2000.0);
  CHECK(r.latest().key_nodes_m._buffer[2].y_m == -10.0);
}

TEST_CASE("a disposed threat reaches the reader as a not-alive notice with its key", "[dds]") {
  Domain domain(kDomainBase + 2, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_ThreatReport> topic(p, profile::threat_report());
  Writer<hexnav_msg_ThreatReport> w(p, topic, profile::threat_report());
  Reader<hexnav_msg_ThreatReport> r(p, topic, profile::threat_report());
  REQUIRE(w.wait_for_readers(1, DDS_SECS(5)));
  hexnav_msg_ThreatReport t{};
  t.source_id = 3;
  t.threat_id = 4;
  t.radius_m = 800;
  REQUIRE(w.write(t) == DDS_RETCODE_OK);
  REQUIRE(w.dispose(t) == DDS_RETCODE_OK);
  WaitSet ws(p);
  ws.attach(r.data_condition(), 1);
  int valid = 0, gone = 0, key = -1;
  for (int tries = 0; tries < 100 && gone == 0; ++tries) {
    ws.wait(DDS_MSECS(50));
    r.take_each([&](const hexnav_msg_ThreatReport& s, const dds_sample_info_t& info) {
      if (info.valid_data) ++valid;
      // A sample not yet taken when its instance is disposed carries the state itself; only an
      // instance with nothing waiting gets a separate invalid (key-only) notice.
      if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED) {
        ++gone;
        key = s.threat_id;
      }
    });
  }
  CHECK(gone == 1);
  CHECK(key == 4);
  CHECK(valid + static_cast<int>(r.counts().not_alive) == 1);
}

TEST_CASE("a guard condition wakes a waitset from another thread", "[dds]") {
  Domain domain(kDomainBase + 3, loopback_config_xml());
  Participant p(domain.id());
  GuardCondition stop(p);
  WaitSet ws(p);
  ws.attach(stop.handle(), 99);
  CHECK(ws.wait(DDS_MSECS(10)) == 0);
  // Triggered from the other thread before or during the wait: either way the wait returns it
  // (a guard stays triggered until reset), so nothing here depends on timing.
  std::thread t([&] { stop.trigger(); });
  dds_attach_t token = 0;
  CHECK(ws.wait(DDS_SECS(5), &token, 1) == 1);
  CHECK(token == 99);
  CHECK(stop.triggered());
  t.join();
}

TEST_CASE("set-up errors throw DdsError naming what failed", "[dds]") {
  Domain domain(kDomainBase + 4, loopback_config_xml());
  Participant p(domain.id());
  CHECK_THROWS_AS(Topic<hexnav_msg_VehicleState>(p, profile::vehicle_state(), "bad topic name with spaces"), DdsError);
  CHECK_THROWS_WITH(Topic<hexnav_msg_VehicleState>(p, profile::vehicle_state(), "bad name"), Catch::Contains("bad name"));
  CHECK_THROWS_AS(Participant(DDS_DOMAIN_DEFAULT - 5), DdsError);
}

TEST_CASE("the built-in loopback config has what docs/platform.md requires", "[dds]") {
  const std::string xml = loopback_config_xml(40);
  CHECK_THAT(xml, Catch::Contains("<NetworkInterface name=\"lo\"/>"));
  CHECK_THAT(xml, Catch::Contains("<AllowMulticast>false</AllowMulticast>"));
  CHECK_THAT(xml, Catch::Contains("<ParticipantIndex>auto</ParticipantIndex>"));
  CHECK_THAT(xml, Catch::Contains("<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>"));
  CHECK_THAT(xml, Catch::Contains("<Peer address=\"127.0.0.1\"/>"));
  // The reliable protocol's repair timing (docs/dds.md#reliability-under-packet-loss), no loss.
  CHECK_THAT(xml, Catch::Contains(reliability_timing_xml()));
  CHECK_THAT(xml, Catch::Contains("<HeartbeatInterval"));
  CHECK_THAT(xml, Catch::Contains("<NackDelay>"));
  CHECK_THAT(xml, !Catch::Contains("XmitLossiness"));
}

TEST_CASE("deploy/cyclonedds-loopback.xml has the built-in config's reliability timing", "[dds]") {
  const char* src = std::getenv("HEXNAV_SOURCE_DIR");
  REQUIRE(src != nullptr);
  std::ifstream in(std::string(src) + "/deploy/cyclonedds-loopback.xml");
  REQUIRE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  // Comments out, no white space between tags: the file's Internal element as one line.
  const std::string raw = text.str();
  std::string xml;
  for (std::size_t i = 0; i < raw.size();) {
    if (raw.compare(i, 4, "<!--") == 0) {
      const std::size_t end = raw.find("-->", i);
      REQUIRE(end != std::string::npos);
      i = end + 3;
    } else {
      xml += raw[i++];
    }
  }
  std::string compact;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    compact += xml[i];
    if (xml[i] == '>') {
      std::size_t j = i + 1;
      while (j < xml.size() && std::isspace(static_cast<unsigned char>(xml[j]))) ++j;
      if (j < xml.size() && xml[j] == '<') i = j - 1;
    }
  }
  xml = compact;
  CHECK_THAT(xml, Catch::Contains(reliability_timing_xml()));
  CHECK_THAT(xml, !Catch::Contains("XmitLossiness"));
}

TEST_CASE("the built-in loopback config with injected loss drops that many per mille, and Cyclone takes it", "[dds]") {
  const hexnav::Result<std::string> lossy_xml = lossy_loopback_config_xml(32, 150);
  REQUIRE(lossy_xml.ok());
  const std::string lossy = *lossy_xml;
  CHECK_THAT(lossy, Catch::Contains("<Internal>"));
  CHECK_THAT(lossy, Catch::Contains("<Test><XmitLossiness>150</XmitLossiness></Test>"));
  CHECK_THAT(lossy, Catch::Contains("<NetworkInterface name=\"lo\"/>"));
  CHECK_THAT(*lossy_loopback_config_xml(32, 0), !Catch::Contains("XmitLossiness"));
  CHECK(*lossy_loopback_config_xml(32, 0) == loopback_config_xml(32));
  CHECK_THAT(hexnav::error_text(lossy_loopback_config_xml(32, -1)), Catch::Contains("-1 per mille is outside [0, 1000]"));
  CHECK_THAT(hexnav::error_text(lossy_loopback_config_xml(32, 1001)), Catch::Contains("1001 per mille"));
  CHECK(lossy_loopback_config_xml(32, 1001).error().kind == hexnav::ErrorKind::out_of_range);
  CHECK_THAT(hexnav::error_text(loss_fragment_xml(-1)), Catch::Contains("-1 per mille is outside [0, 1000]"));
  REQUIRE(loss_fragment_xml(150).ok());
  CHECK_THAT(*loss_fragment_xml(150), Catch::Contains("<XmitLossiness>150</XmitLossiness>"));
  // Cyclone 0.10 refuses a config with an element it does not know: both are valid.
  for (const std::string& xml : {loopback_config_xml(), lossy}) {
    Domain domain(kDomainBase + 5, xml);
    Participant p(domain.id());
    CHECK(p.handle() > 0);
  }
}

TEST_CASE("a writer says how many bytes it sent again, 0 when nothing was lost, -1 for no writer", "[dds]") {
  Domain domain(kDomainBase + 6, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_VehicleState> topic(p, profile::vehicle_state());
  Writer<hexnav_msg_VehicleState> w(p, topic, profile::vehicle_state());
  Reader<hexnav_msg_VehicleState> r(p, topic, profile::vehicle_state());
  REQUIRE(w.wait_for_readers(1, DDS_SECS(5)));
  hexnav_msg_VehicleState s{};
  s.vehicle_id = 1;
  s.seq = 1;
  REQUIRE(w.write(s) == DDS_RETCODE_OK);
  // In one process Cyclone delivers without the network: nothing to repair.
  CHECK(w.rexmit_bytes() == 0);
  CHECK(writer_rexmit_bytes(r.handle()) == -1);  // a reader has no such statistic
  CHECK(writer_rexmit_bytes(0) == -1);
}

TEST_CASE("WriterPartitions: partition names as the table keeps them", "[dds][security]") {
  CHECK(WriterPartitions::encode("v2") == ((1ULL << 32) | 2));
  CHECK(WriterPartitions::encode("src7") == ((2ULL << 32) | 7));
  CHECK(WriterPartitions::encode("v4294967295") == ((1ULL << 32) | 4294967295ULL));
  for (const char* not_hexnav : {"", "v", "src", "*", "v*", "v01", "v-1", "v4294967296", "vx", "w2", "DDSPerf:1"}) {
    INFO(not_hexnav);
    CHECK(WriterPartitions::encode(not_hexnav) == 0);
  }
}

// docs/security.md#vehicles-are-separated: the reader's listener resolves each writer as it
// matches, before its first sample can be taken; check() reads the table only. A writer the
// table does not know is `unknown` (its samples are rejected by the callers), never looked up.
TEST_CASE("WriterPartitions: writers resolved as they match, checked per sample without a look-up, unknown writers unknown",
          "[dds][security]") {
  Domain domain(kDomainBase + 7, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_VehicleState> topic(p, profile::vehicle_state());
  WriterPartitions writers;
  // (keep-all: both writers write each vehicle's instance, and every sample is judged)
  Reader<hexnav_msg_VehicleState> r(p, topic, Qos(profile::vehicle_state()).keep_all(), "*", writers);
  Reader<hexnav_msg_VehicleState> unchecked(p, topic, Qos(profile::vehicle_state()).keep_all(), "*");  // no table: its writers never resolved
  Writer<hexnav_msg_VehicleState> v3(p, topic, profile::vehicle_state(), "v3");
  Writer<hexnav_msg_VehicleState> src3(p, topic, profile::vehicle_state(), "src3");
  REQUIRE(v3.wait_for_readers(2, DDS_SECS(5)));
  REQUIRE(src3.wait_for_readers(2, DDS_SECS(5)));
  // Both resolved at the match, before anything was written.
  CHECK(writers.lookups() == 2);
  CHECK(writers.failures() == 0);
  hexnav_msg_VehicleState s{};
  for (std::uint32_t id : {3u, 4u}) {
    s.vehicle_id = id;
    ++s.seq;
    REQUIRE(v3.write(s) == DDS_RETCODE_OK);
    REQUIRE(src3.write(s) == DDS_RETCODE_OK);
  }
  int in = 0, not_in = 0, unknown = 0;
  r.take_each([&](const hexnav_msg_VehicleState& m, const dds_sample_info_t& i) {
    REQUIRE(i.valid_data);
    switch (writers.check(i, WriterPartitions::Prefix::vehicle, m.vehicle_id)) {
      case WriterPartitions::Verdict::in: ++in; CHECK(m.vehicle_id == 3); break;
      case WriterPartitions::Verdict::not_in: ++not_in; break;
      case WriterPartitions::Verdict::unknown: ++unknown; break;
    }
    // src3's writer is in source 3's partition (whatever the sample's vehicle_id), v3's is not
    CHECK(writers.writer_in(i, WriterPartitions::Prefix::source, 3) != writers.writer_in(i, WriterPartitions::Prefix::vehicle, 3));
  });
  CHECK(in == 1);      // v3's sample of vehicle 3
  CHECK(not_in == 3);  // v3's of vehicle 4, src3's of vehicles 3 and 4
  CHECK(unknown == 0);
  CHECK(writers.lookups() == 2);  // per writer, not per sample
  // The same samples on a reader whose writers were never resolved into a table: unknown.
  WriterPartitions never;
  int unknown_unchecked = 0;
  unchecked.take_each([&](const hexnav_msg_VehicleState& m, const dds_sample_info_t& i) {
    unknown_unchecked += never.check(i, WriterPartitions::Prefix::vehicle, m.vehicle_id) == WriterPartitions::Verdict::unknown;
  });
  CHECK(unknown_unchecked == 4);
  CHECK(never.lookups() == 0);
  WriterPartitions empty;
  dds_sample_info_t info{};
  info.publication_handle = 12345;
  CHECK(empty.check(info, WriterPartitions::Prefix::vehicle, 3) == WriterPartitions::Verdict::unknown);
  info.publication_handle = 0;
  CHECK(empty.check(info, WriterPartitions::Prefix::vehicle, 3) == WriterPartitions::Verdict::unknown);
  // A look-up of a writer the reader does not match fails (counted), and nothing is known of it.
  CHECK_FALSE(empty.resolve(r.handle(), 12345));
  CHECK(empty.failures() == 1);
}

TEST_CASE("a fleet's clock reaches its own vehicle's reader only, the default partition's reaches every one", "[dds]") {
  Domain domain(kDomainBase + 7, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_SimClock> topic(p, profile::sim_clock());
  // Plain: vehicle N's clock in v<N> only, its reader in the default partition and v<N>.
  REQUIRE(fleet_clock_partition(1) == "v1");
  REQUIRE(clock_reader_partitions(1) == std::vector<std::string>{"", "v1"});
  Writer<hexnav_msg_SimClock> lone(p, topic, profile::sim_clock());  // a lone vehicle's simulator
  Writer<hexnav_msg_SimClock> w1(p, topic, profile::sim_clock(), fleet_clock_partition(1));
  Writer<hexnav_msg_SimClock> w2(p, topic, profile::sim_clock(), fleet_clock_partition(2));
  Reader<hexnav_msg_SimClock> r1(p, topic, profile::sim_clock(), clock_reader_partitions(1));
  // A witness in every partition (as the bridge and the tests read): it takes all three.
  Reader<hexnav_msg_SimClock> all(p, topic, Qos(profile::sim_clock()).keep_all(), "*");
  REQUIRE(all.wait_for_writers(3, DDS_SECS(5)));
  REQUIRE(r1.wait_for_writers(2, DDS_SECS(5)));
  CHECK(w2.matched() == 1);  // the witness only
  hexnav_msg_SimClock c{};
  c.vehicle_id = 7;
  c.tick = 70;
  REQUIRE(lone.write(c) == DDS_RETCODE_OK);
  c.vehicle_id = 1;
  c.tick = 10;
  REQUIRE(w1.write(c) == DDS_RETCODE_OK);
  c.vehicle_id = 2;
  c.tick = 20;
  REQUIRE(w2.write(c) == DDS_RETCODE_OK);
  // In one process Cyclone delivers to every reader before write() returns; the witness shows it.
  WaitSet ws(p);
  ws.attach(all.data_condition(), 1);
  std::vector<std::uint64_t> witnessed;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (witnessed.size() < 3 && std::chrono::steady_clock::now() < deadline) {
    ws.wait(DDS_MSECS(100));
    all.take_each([&](const hexnav_msg_SimClock& x, const dds_sample_info_t& info) {
      if (info.valid_data) witnessed.push_back(x.tick);
    });
  }
  REQUIRE(witnessed == std::vector<std::uint64_t>{70, 10, 20});
  std::vector<std::uint64_t> mine;
  r1.take_each([&](const hexnav_msg_SimClock& x, const dds_sample_info_t& info) {
    if (info.valid_data) mine.push_back(x.tick);
  });
  std::sort(mine.begin(), mine.end());
  CHECK(mine == std::vector<std::uint64_t>{10, 70});
}

TEST_CASE("a lockstep fleet's state reaches its own vehicle's executive only, the default partition's reaches every one", "[dds]") {
  Domain domain(kDomainBase + 8, loopback_config_xml());
  Participant p(domain.id());
  Topic<hexnav_msg_VehicleState> topic(p, profile::vehicle_state());
  // Plain: vehicle N's state in v<N>, its lockstep executive's reader in the default partition and v<N>.
  REQUIRE(fleet_state_partition(1) == "v1");
  REQUIRE(lockstep_state_partitions(1) == std::vector<std::string>{"", "v1"});
  Writer<hexnav_msg_VehicleState> lone(p, topic, profile::vehicle_state());  // a lone vehicle's simulator or autopilot
  Writer<hexnav_msg_VehicleState> w1(p, topic, profile::vehicle_state(), fleet_state_partition(1));
  Writer<hexnav_msg_VehicleState> w2(p, topic, profile::vehicle_state(), fleet_state_partition(2));
  WriterPartitions writers;
  Reader<hexnav_msg_VehicleState> r1(p, topic, profile::vehicle_state(), lockstep_state_partitions(1), writers);
  Reader<hexnav_msg_VehicleState> all(p, topic, Qos(profile::vehicle_state()).keep_all(), "*");  // an observer
  REQUIRE(all.wait_for_writers(3, DDS_SECS(5)));
  REQUIRE(r1.wait_for_writers(2, DDS_SECS(5)));
  CHECK(w2.matched() == 1);  // the observer only
  CHECK(w1.matched() == 2);
  hexnav_msg_VehicleState m{};
  m.vehicle_id = 7;
  m.seq = 70;
  REQUIRE(lone.write(m) == DDS_RETCODE_OK);
  m.vehicle_id = 1;
  m.seq = 10;
  REQUIRE(w1.write(m) == DDS_RETCODE_OK);
  m.vehicle_id = 2;
  m.seq = 20;
  REQUIRE(w2.write(m) == DDS_RETCODE_OK);
  WaitSet ws(p);
  ws.attach(all.data_condition(), 1);
  std::vector<std::uint64_t> witnessed;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (witnessed.size() < 3 && std::chrono::steady_clock::now() < deadline) {
    ws.wait(DDS_MSECS(100));
    all.take_each([&](const hexnav_msg_VehicleState& x, const dds_sample_info_t& info) {
      if (info.valid_data) witnessed.push_back(x.seq);
    });
  }
  REQUIRE(witnessed == std::vector<std::uint64_t>{70, 10, 20});
  std::vector<std::uint64_t> mine;
  r1.take_each([&](const hexnav_msg_VehicleState& x, const dds_sample_info_t& info) {
    if (info.valid_data) mine.push_back(x.seq);
  });
  std::sort(mine.begin(), mine.end());
  CHECK(mine == std::vector<std::uint64_t>{10, 70});
}
