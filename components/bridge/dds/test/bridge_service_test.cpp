// BridgeService over DDS in one process: what it draws from samples written here (docs/bridge.md).
#include "hexnav/bridge/bridge_service.hpp"
#include "hexnav/bridge/tap.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <limits>
#include <thread>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"

using namespace hexnav;

namespace {

// Every case its own domain id, on loopback.
constexpr int kDomainBase = 156;

// A service that must open (a failure shows its Error).
std::unique_ptr<bridge::BridgeService> open(const bridge::BridgeOptions& o) {
  auto r = bridge::BridgeService::open(o);
  INFO(error_text(r));
  REQUIRE(r.ok());
  return std::move(*r);
}

template <class F>
bool eventually(F&& f, std::chrono::seconds limit = std::chrono::seconds(20)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!f()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::vector<nlohmann::json> payloads(bridge::Client& c) {
  std::vector<nlohmann::json> out;
  for (const auto& f : c.take())
    if ((*f)[0] == '\x01') out.push_back(nlohmann::json::parse(f->substr(13)));
  return out;
}

// A bridge on its own domain with a client subscribed to its pop-ups' channel from the start.
struct ThreatScene {
  explicit ThreatScene(int domain_id) : domain(domain_id, dds::loopback_config_xml()), svc(open(options(domain_id))) {
    REQUIRE(svc->hub().subscribe(early, 1, channel).ok());
  }
  static bridge::BridgeOptions options(int domain_id) {
    bridge::BridgeOptions o;
    o.domain = domain_id;
    return o;
  }
  // A client subscribing now: what it is handed is what the bridge latched.
  std::shared_ptr<bridge::Client> late() {
    auto c = svc->hub().connect(1000, nullptr);
    REQUIRE(svc->hub().subscribe(c, 1, channel).ok());
    return c;
  }
  dds::Domain domain;
  std::unique_ptr<bridge::BridgeService> svc;
  const std::uint32_t channel = *svc->hub().channel_id("/hexnav/scene/threats");
  std::shared_ptr<bridge::Client> early = svc->hub().connect(1000, nullptr);
};

hexnav_msg_ThreatReport popup(std::uint32_t source, std::int32_t threat, const char* name) {
  hexnav_msg_ThreatReport r{};
  r.source_id = source;
  r.threat_id = threat;
  dds::set_bounded(r.name, name);
  r.center_m = {100.0, 200.0};
  r.radius_m = 50.0;
  r.generation = 1;
  return r;
}

}  // namespace

TEST_CASE("the bridge rejects a VehicleState with NaN, naming it, and draws the next good one", "[bridge][dds]") {
  dds::Domain domain(kDomainBase, dds::loopback_config_xml());
  bridge::BridgeOptions o;
  o.domain = kDomainBase;
  const std::unique_ptr<bridge::BridgeService> svc = open(o);
  auto& hub = svc->hub();
  auto client = hub.connect(1000, nullptr);
  REQUIRE(hub.subscribe(client, 1, *hub.channel_id("/tf")).ok());

  dds::Participant p(domain.id());
  dds::Topic<hexnav_msg_VehicleState> t(p, dds::profile::vehicle_state());
  dds::Writer<hexnav_msg_VehicleState> w(p, t, dds::profile::vehicle_state());
  REQUIRE(w.wait_for_readers(1, DDS_SECS(10)));
  hexnav_msg_VehicleState s{};
  s.vehicle_id = 3;
  s.seq = 1;
  s.x_m = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(w.write(s) == DDS_RETCODE_OK);
  s.seq = 2;
  s.x_m = 5.0;
  s.y_m = 6.0;
  s.stamp_ns = 100000000;
  REQUIRE(w.write(s) == DDS_RETCODE_OK);
  REQUIRE(eventually([&] { return svc->counters().samples >= 2; }));
  const auto c = svc->counters();
  CHECK(c.rejected == 1);
  CHECK(c.last_error == "vehicle_state(vehicle 3, seq 1): x_m, y_m and heading_rad must be finite");
  const auto tf = payloads(*client);
  REQUIRE(tf.size() == 1);
  CHECK(tf[0]["child_frame_id"] == "vehicle_3");
  CHECK(tf[0]["translation"]["x"] == 5.0);
  CHECK(tf[0]["timestamp"]["nsec"] == 100000000);
  REQUIRE(svc->stop().ok());
}

TEST_CASE("a disposed pop-up is deleted from the scene and no longer latched for a late subscriber", "[bridge][dds]") {
  ThreatScene scene(kDomainBase + 1);
  dds::Participant p(scene.domain.id());
  dds::Topic<hexnav_msg_ThreatReport> t(p, dds::profile::threat_report());
  dds::Writer<hexnav_msg_ThreatReport> w(p, t, dds::profile::threat_report());
  REQUIRE(w.wait_for_readers(1, DDS_SECS(10)));
  const hexnav_msg_ThreatReport r = popup(2, 7, "p7");
  REQUIRE(w.write(r) == DDS_RETCODE_OK);
  REQUIRE(eventually([&] { return scene.svc->counters().samples >= 1; }));
  // Latched while it is active.
  const auto latched = payloads(*scene.late());
  REQUIRE(latched.size() == 1);
  CHECK(latched[0]["entities"][0]["id"] == "popup/2/7");

  REQUIRE(w.dispose(r) == DDS_RETCODE_OK);
  REQUIRE(eventually([&] { return scene.svc->counters().samples >= 2; }));
  const auto seen = payloads(*scene.early);
  REQUIRE(seen.size() == 2);
  CHECK(seen[0]["entities"][0]["id"] == "popup/2/7");
  CHECK(seen[1]["deletions"][0]["id"] == "popup/2/7");
  CHECK(seen[1]["entities"].empty());
  CHECK(scene.late()->take().empty());
  REQUIRE(scene.svc->stop().ok());
}

TEST_CASE("a pop-up disposed before the tap took it comes as one valid sample of a disposed instance", "[bridge][dds]") {
  // Cyclone adds no not-alive notice for a disposal while the instance's latest sample is unread:
  // that sample's own info says disposed. A bridge behind a fast lockstep flight sees exactly this.
  dds::Domain domain(kDomainBase + 4, dds::loopback_config_xml());
  dds::Participant p(domain.id());
  bridge::TopicTap tap(p, {"hexnav/threat_report"});
  dds::Topic<hexnav_msg_ThreatReport> t(p, dds::profile::threat_report());
  dds::Writer<hexnav_msg_ThreatReport> w(p, t, dds::profile::threat_report());
  REQUIRE(w.wait_for_readers(1, DDS_SECS(10)));
  const hexnav_msg_ThreatReport r = popup(1, 3, "p3");
  REQUIRE(w.write(r) == DDS_RETCODE_OK);
  REQUIRE(w.dispose(r) == DDS_RETCODE_OK);
  REQUIRE(dds_wait_for_acks(w.handle(), DDS_SECS(10)) == DDS_RETCODE_OK);
  std::vector<std::pair<bool, bool>> got;  // valid, disposed
  tap.poll(0, [&](const bridge::TapSample& s) { got.emplace_back(s.valid, s.disposed); });
  REQUIRE(got.size() == 1);
  CHECK(got[0].first);
  CHECK(got[0].second);
}

TEST_CASE("a valid pop-up sample of an already disposed instance is drawn and deleted, and not latched", "[bridge][dds]") {
  ThreatScene scene(kDomainBase + 5);
  const hexnav_msg_ThreatReport r = popup(2, 9, "p9");
  scene.svc->offer({dds::TopicTraits<hexnav_msg_ThreatReport>::name, {}, &r, true, true, 0});
  const auto seen = payloads(*scene.early);
  REQUIRE(seen.size() == 2);
  CHECK(seen[0]["entities"][0]["id"] == "popup/2/9");
  CHECK(seen[1]["deletions"][0]["id"] == "popup/2/9");
  CHECK(scene.late()->take().empty());
  REQUIRE(scene.svc->stop().ok());
}

TEST_CASE("a VehicleState sent again by lockstep's hand-over (same vehicle, same seq) is one state", "[bridge][dds]") {
  hexnav::bridge::StateRepeats r;
  hexnav_msg_VehicleState v{};
  const auto sample = [&](std::uint32_t id, std::uint64_t seq) {
    v.vehicle_id = id;
    v.seq = seq;
    return hexnav::bridge::TapSample{hexnav::dds::TopicTraits<hexnav_msg_VehicleState>::name, {}, &v, true, false, 0};
  };
  CHECK_FALSE(r.repeat(sample(1, 1)));
  CHECK(r.repeat(sample(1, 1)));   // the tick's state again
  CHECK_FALSE(r.repeat(sample(2, 1)));  // another vehicle's first
  CHECK_FALSE(r.repeat(sample(1, 2)));
  CHECK(r.repeat(sample(1, 2)));
  CHECK(r.count() == 2);
  hexnav_msg_SimClock c{};
  CHECK_FALSE(r.repeat({hexnav::dds::TopicTraits<hexnav_msg_SimClock>::name, {}, &c, true, false, 0}));  // only states
}

TEST_CASE("a mission with a geodetic origin: each pose is also a foxglove.LocationFix on the Earth", "[bridge][dds][geo]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hexnav-bridge-geo-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path scen = dir / "geo.yaml";
  std::ofstream(scen) << "name: geo-5\ngrid: {rows: 5, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [4, 4]\n"
                         "origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488.0}\n";
  dds::Domain domain(kDomainBase + 3, dds::loopback_config_xml());
  bridge::BridgeOptions o;
  o.domain = kDomainBase + 3;
  o.scenario = scen.string();
  const std::unique_ptr<bridge::BridgeService> svc = open(o);
  auto& hub = svc->hub();
  auto client = hub.connect(1000, nullptr);
  REQUIRE(hub.subscribe(client, 1, *hub.channel_id("/hexnav/location")).ok());

  dds::Participant p(domain.id());
  dds::Topic<hexnav_msg_VehicleState> t(p, dds::profile::vehicle_state());
  dds::Writer<hexnav_msg_VehicleState> w(p, t, dds::profile::vehicle_state());
  REQUIRE(w.wait_for_readers(1, DDS_SECS(10)));
  hexnav_msg_VehicleState s{};
  s.vehicle_id = 2;
  s.seq = 1;
  s.x_m = 1500.0;
  s.y_m = 800.0;
  s.stamp_ns = 200000000;
  REQUIRE(w.write(s) == DDS_RETCODE_OK);
  REQUIRE(eventually([&] { return svc->counters().samples >= 1; }));
  const auto fixes = payloads(*client);
  REQUIRE(fixes.size() == 1);
  const GeoPoint want = GeoFrame(GeoOrigin{{47.3977, 8.5456, 488.0}, {0.0, 0.0}}).to_geo({1500.0, 800.0});
  CHECK(fixes[0]["frame_id"] == "vehicle_2");
  CHECK(fixes[0]["latitude"].get<double>() == Approx(want.lat_deg).epsilon(1e-12));
  CHECK(fixes[0]["longitude"].get<double>() == Approx(want.lon_deg).epsilon(1e-12));
  CHECK(fixes[0]["latitude"].get<double>() > 47.3977);  // 800 m north of the origin
  CHECK(fixes[0]["altitude"].get<double>() == Approx(488.0 + GeoOrigin::kDefaultFlightAltM));
  CHECK(fixes[0]["timestamp"]["nsec"] == 200000000);
  REQUIRE(svc->stop().ok());
  std::filesystem::remove_all(dir);
}

TEST_CASE("BridgeService::open refuses a scenario or a recording it cannot open, naming the file", "[bridge][dds][errors]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hexnav-bridge-open-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  bridge::BridgeOptions o;
  o.domain = kDomainBase + 4;
  o.scenario = (dir / "missing.yaml").string();
  auto r = bridge::BridgeService::open(o);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().to_string(), Catch::Contains("missing.yaml"));
  std::ofstream(dir / "bad.yaml") << "name: bad\ngrid: {rows: 0, cols: 5, spacing_m: 1000}\n";
  o.scenario = (dir / "bad.yaml").string();
  r = bridge::BridgeService::open(o);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().to_string(), Catch::Contains("bad.yaml"));
  o.scenario.clear();
  o.record = (dir / "no-such-dir" / "r.mcap").string();
  r = bridge::BridgeService::open(o);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().to_string(), Catch::Contains("r.mcap"));
  std::filesystem::remove_all(dir);
}
