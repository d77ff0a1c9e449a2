#include "hexnav/bridge/bridge_service.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "hexnav/bridge/scene.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/dds/topics.hpp"
#include "hexnav/msgs/idl_schemas.hpp"

namespace hexnav::bridge {

namespace {

template <class T>
bool is(const TapSample& s) {
  return s.topic == dds::TopicTraits<T>::name;
}
template <class T>
const T& as(const TapSample& s) {
  return *static_cast<const T*>(s.sample);
}

// Loose JSON schemas of hexnav's own (the objects' top-level fields); the well-known schemas'
// full definitions are Foxglove's, which tests/web validates every message against.
std::string json_schema(const char* title, std::initializer_list<const char*> fields) {
  nlohmann::json props = nlohmann::json::object();
  for (const char* f : fields) props[f] = nlohmann::json::object();
  return nlohmann::json{{"title", title}, {"type", "object"}, {"properties", props}}.dump();
}

const char* mode_name(int m) {
  static const char* kNames[] = {"idle", "following", "avoiding", "holding", "arrived", "aborted"};
  return m >= 0 && m < 6 ? kNames[m] : "unknown";
}

// The instance a durable sample latches under: its key fields.
std::string instance_key(const TapSample& s) {
  if (is<hexnav_msg_ThreatReport>(s)) {
    const auto& t = as<hexnav_msg_ThreatReport>(s);
    return std::to_string(t.source_id) + "/" + std::to_string(t.threat_id);
  }
  // Every other keyed hexnav type has vehicle_id first (uint32 at offset 0 of the C struct).
  return std::to_string(*static_cast<const std::uint32_t*>(s.sample));
}

bool durable(std::string_view topic) {
  return topic == "hexnav/mission_request" || topic == "hexnav/global_path" || topic == "hexnav/replan_request" ||
         topic == "hexnav/threat_report" || topic == "hexnav/executive_status" || topic == "hexnav/planner_status";
}

}  // namespace

// Every failure open() can meet comes back as its Error: the recording's and the scenario's
// (opened first, so nothing of DDS exists when a file is wrong), and DDS's own DdsError (a
// constructor of the entities it owns cannot return a Result), said at the domain.
Result<std::unique_ptr<BridgeService>> BridgeService::open(const BridgeOptions& o) {
  std::optional<Scenario> scenario;
  if (!o.scenario.empty()) {
    Result<Scenario> sc = load_scenario(o.scenario);
    if (!sc) return sc.error();
    scenario.emplace(std::move(*sc));
  }
  std::optional<mcap::TopicRecording> recording;
  if (!o.record.empty()) {
    auto r = mcap::TopicRecording::open(o.record);
    if (!r) return r.error();
    recording.emplace(std::move(*r));
  }
  try {
    return std::unique_ptr<BridgeService>(new BridgeService(o, std::move(recording), scenario ? &*scenario : nullptr));
  } catch (const dds::DdsError& e) {
    return Error{"DDS domain " + std::to_string(o.domain), e.what(), ErrorKind::unavailable};
  }
}

BridgeService::BridgeService(const BridgeOptions& o, std::optional<mcap::TopicRecording> recording, const Scenario* scenario)
    : o_(o), recording_(std::move(recording)) {
  participant_ = std::make_unique<dds::Participant>(static_cast<dds_domainid_t>(o_.domain));
  tap_ = std::make_unique<TopicTap>(*participant_);
  std::vector<ChannelInfo> channels;
  std::uint32_t id = 1;
  const auto add = [&](std::string topic, std::string enc, std::string name, std::string schema, std::string schema_enc) {
    channels.push_back({id, std::move(topic), std::move(enc), std::move(name), std::move(schema), std::move(schema_enc)});
    return id++;
  };
  const std::string scene = json_schema("foxglove.SceneUpdate", {"deletions", "entities"});
  ch_map_ = add("/hexnav/scene/map", "json", "foxglove.SceneUpdate", scene, "jsonschema");
  ch_threats_ = add("/hexnav/scene/threats", "json", "foxglove.SceneUpdate", scene, "jsonschema");
  ch_paths_ = add("/hexnav/scene/paths", "json", "foxglove.SceneUpdate", scene, "jsonschema");
  ch_trails_ = add("/hexnav/scene/trails", "json", "foxglove.SceneUpdate", scene, "jsonschema");
  ch_tf_ = add("/tf", "json", "foxglove.FrameTransform",
               json_schema("foxglove.FrameTransform", {"timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"}),
               "jsonschema");
  ch_location_ = add("/hexnav/location", "json", "foxglove.LocationFix",
                     json_schema("foxglove.LocationFix", {"timestamp", "frame_id", "latitude", "longitude", "altitude",
                                                          "position_covariance", "position_covariance_type"}),
                     "jsonschema");
  ch_flight_ = add("/hexnav/flight", "json", "hexnav.FlightStatus",
                   json_schema("hexnav.FlightStatus", {"vehicle_id", "t_s", "mode", "plan_id", "subpath", "key_nodes", "progress",
                                                      "clearance_m", "x_m", "y_m", "finished"}),
                   "jsonschema");
  for (const std::string& t : tap_->readers()) {
    const msgs::IdlSchema* s = msgs::idl_schema(t);
    if (s == nullptr) continue;
    raw_channel_[t] = add(t, "cdr", std::string(s->type_name), std::string(s->idl), "omgidl");
  }
  hub_ = std::make_unique<Hub>(std::move(channels));
  if (scenario != nullptr) {
    set_map(*scenario, 0);
    map_from_ = o_.scenario;
  }
  thread_ = std::thread([this] { run(); });
}

BridgeService::~BridgeService() { (void)stop(); }

Result<void> BridgeService::stop() {
  if (!stop_.exchange(true)) {
    tap_->wake();
    if (thread_.joinable()) thread_.join();
    if (recording_) {
      if (auto r = recording_->close(); !r) record_error_ = r.error();
    }
  }
  if (record_error_) return *record_error_;
  return {};
}

BridgeCounters BridgeService::counters() const {
  std::lock_guard<std::mutex> l(counters_m_);
  return counters_;
}

void BridgeService::run() {
  while (!stop_.load()) tap_->poll(DDS_MSECS(200), [this](const TapSample& s) { on_sample(s); });
}

void BridgeService::set_map(const Scenario& sc, std::int64_t t_ns) {
  static const std::string kKey;
  hub_->publish(ch_map_, static_cast<std::uint64_t>(t_ns), map_scene(sc, t_ns), &kKey);
  if (sc.origin) {
    geo_.emplace(*sc.origin);
  } else {
    geo_.reset();
  }
}

void BridgeService::publish_flight(std::uint32_t vehicle) {
  const VehicleView& v = vehicles_[vehicle];
  const double progress = v.key_nodes > 1 ? std::min(1.0, static_cast<double>(v.subpath) / (v.key_nodes - 1)) : 0.0;
  const std::string key = std::to_string(vehicle);
  hub_->publish(ch_flight_, static_cast<std::uint64_t>(v.t_ns),
                nlohmann::json{{"vehicle_id", vehicle},
                               {"t_s", static_cast<double>(v.t_ns) / 1e9},
                               {"mode", mode_name(v.mode)},
                               {"plan_id", v.plan_id},
                               {"subpath", v.subpath},
                               {"key_nodes", v.key_nodes},
                               {"progress", v.mode == 4 ? 1.0 : progress},
                               {"clearance_m", v.clearance_m},
                               {"x_m", v.pos.x},
                               {"y_m", v.pos.y},
                               {"finished", v.sim_state == 2}}
                    .dump(),
                &key);
}

void BridgeService::reject(std::string why) {
  std::lock_guard<std::mutex> l(counters_m_);
  ++counters_.rejected;
  counters_.last_error = std::move(why);
}

void BridgeService::on_sample(const TapSample& s) {
  handle(s);
  // Counted once handled: a reader of counters() that sees the sample counted sees its messages.
  std::lock_guard<std::mutex> l(counters_m_);
  ++counters_.samples;
}

void BridgeService::handle(const TapSample& s) {
  if (repeats_.repeat(s)) return;
  const std::uint64_t t = clock_.log_time(s);
  if (s.valid && recording_ && recording_->write(s.topic, t, publish_time(s, t), s.cdr)) {
    std::lock_guard<std::mutex> l(counters_m_);
    ++counters_.recorded;
  }
  const auto tns = static_cast<std::int64_t>(t);
  // Raw CDR, the durable topics latched per instance (a disposal forgets it). A valid sample may
  // come with its instance already disposed (the disposal arrived before it was taken: the reader
  // then adds no notice of its own): the sample, then the disposal.
  if (const auto it = raw_channel_.find(std::string(s.topic)); it != raw_channel_.end()) {
    const std::string key = instance_key(s);
    if (s.valid) hub_->publish(it->second, t, std::string(s.cdr), durable(s.topic) && !s.disposed ? &key : nullptr);
    if (s.disposed && durable(s.topic)) hub_->unlatch(it->second, key);
  }
  if (is<hexnav_msg_ThreatReport>(s)) {
    const auto& r = as<hexnav_msg_ThreatReport>(s);
    const std::string key = std::to_string(r.source_id) + "/" + std::to_string(r.threat_id);
    if (s.valid && !(std::isfinite(r.center_m.x_m) && std::isfinite(r.center_m.y_m) && std::isfinite(r.radius_m) && r.radius_m > 0)) {
      reject("threat_report(source " + std::to_string(r.source_id) + ", threat " + std::to_string(r.threat_id) +
             "): center_m and radius_m must be finite and radius_m > 0");
      return;
    }
    // Valid and already disposed (see above): the pop-up appears and goes.
    if (s.valid) {
      hub_->publish(ch_threats_, t, popup_scene(r.source_id, r.threat_id, r.name, {r.center_m.x_m, r.center_m.y_m}, r.radius_m, tns),
                    s.disposed ? nullptr : &key);
    }
    if (s.disposed) hub_->publish(ch_threats_, t, popup_deletion(r.source_id, r.threat_id, tns), nullptr, &key);
    return;
  }
  if (!s.valid) return;
  if (is<hexnav_msg_MissionRequest>(s)) {
    const auto& m = as<hexnav_msg_MissionRequest>(s);
    const Result<Scenario> sc = dds::scenario_from_request(m);
    if (!sc) {
      reject(sc.error().to_string());
      return;
    }
    set_map(*sc, tns);
    map_from_ = "mission_request";
  } else if (is<hexnav_msg_GlobalPath>(s)) {
    const auto& g = as<hexnav_msg_GlobalPath>(s);
    if (g.status != hexnav_msg_PLAN_OK) return;
    std::vector<Vec2> pts;
    for (std::uint32_t i = 0; i < g.key_nodes_m._length; ++i) {
      const auto& k = g.key_nodes_m._buffer[i];
      if (!std::isfinite(k.x_m) || !std::isfinite(k.y_m)) {
        reject("global_path(vehicle " + std::to_string(g.vehicle_id) + ", plan " + std::to_string(g.plan_id) + ").key_nodes_m[" +
               std::to_string(i) + "]: not finite");
        return;
      }
      pts.push_back({k.x_m, k.y_m});
    }
    const std::string key = std::to_string(g.vehicle_id);
    hub_->publish(ch_paths_, t, path_scene(g.vehicle_id, g.plan_id, pts, tns), &key);
    VehicleView& v = vehicles_[g.vehicle_id];
    if (g.plan_id >= v.plan_id) v.key_nodes = static_cast<int>(pts.size());
  } else if (is<hexnav_msg_VehicleState>(s)) {
    const auto& st = as<hexnav_msg_VehicleState>(s);
    if (!std::isfinite(st.x_m) || !std::isfinite(st.y_m) || !std::isfinite(st.heading_rad)) {
      reject("vehicle_state(vehicle " + std::to_string(st.vehicle_id) + ", seq " + std::to_string(st.seq) +
             "): x_m, y_m and heading_rad must be finite");
      return;
    }
    VehicleView& v = vehicles_[st.vehicle_id];
    v.pos = {st.x_m, st.y_m};
    v.t_ns = st.stamp_ns;
    const std::string key = std::to_string(st.vehicle_id);
    hub_->publish(ch_tf_, t, frame_transform(st.vehicle_id, v.pos, st.heading_rad, st.stamp_ns), &key);
    if (geo_) {  // placed on the Earth by the mission's origin, at its flight altitude
      GeoPoint g = geo_->to_geo(v.pos);
      g.alt_m = geo_->origin().point.alt_m + geo_->origin().flight_alt_m;
      hub_->publish(ch_location_, t, location_fix(st.vehicle_id, g, st.stamp_ns), &key);
    }
    v.trail.push_back(v.pos);
    if (v.trail.size() > o_.trail_points) v.trail.pop_front();
    if (v.states++ % o_.trail_every == 0) {
      const std::vector<Vec2> pts(v.trail.begin(), v.trail.end());
      hub_->publish(ch_trails_, t, trail_scene(st.vehicle_id, pts, st.stamp_ns), &key);
      publish_flight(st.vehicle_id);
    }
  } else if (is<hexnav_msg_ExecutiveStatus>(s)) {
    const auto& e = as<hexnav_msg_ExecutiveStatus>(s);
    VehicleView& v = vehicles_[e.vehicle_id];
    v.mode = static_cast<int>(e.mode);
    v.plan_id = e.plan_id;
    v.subpath = e.subpath;
    v.clearance_m = e.clearance_m;
    publish_flight(e.vehicle_id);
  } else if (is<hexnav_msg_SimClock>(s)) {
    const auto& c = as<hexnav_msg_SimClock>(s);
    hub_->publish_time(t);
    VehicleView& v = vehicles_[c.vehicle_id];
    const int before = v.sim_state;
    v.sim_state = static_cast<int>(c.state);
    if (v.sim_state != before) publish_flight(c.vehicle_id);
  }
}

}  // namespace hexnav::bridge
