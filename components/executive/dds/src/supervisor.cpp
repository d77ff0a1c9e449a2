#include "hexnav/executive/adapter/supervisor.hpp"

#include <cstdint>
#include <exception>
#include <limits>
#include <fmt/format.h>

#include "hexnav/dds/mission.hpp"

namespace hexnav::executive::adapter {

namespace dds = hexnav::dds;

namespace {

constexpr std::int64_t kSecond_ns = 1'000'000'000;

// The scenario a mission was built from, kept only for the accepted line.
struct Built {
  std::unique_ptr<Mission> mission;
  Scenario scenario;
};

Result<Built> build(const hexnav_msg_MissionRequest& m) {
  try {
    Result<Scenario> scenario = dds::scenario_from_request(m);
    if (!scenario) return scenario.error();
    Result<ExecutiveConfig> config = ExecutiveConfig::from_overrides(scenario->uav, scenario->source);
    if (!config) return config.error();
    ExecutiveConfig c = *config;
    c.popup_capacity = kMaxThreats;
    if (const Result<void> ok = c.validate(); !ok.ok()) return ok.error().within(dds::describe(m) + ".uav");
    auto mission = std::make_unique<Mission>();
    mission->mission_id = m.mission_id;
    mission->name = scenario->name;
    mission->config = c;
    mission->limits = StateLimits::from(c, scenario->map.grid());
    mission->exec = std::make_unique<Executive>(scenario->map, c);
    // Who it is among the vehicles whose states share the topic, and the separation to keep
    // from them (fleet.separation_m; a lone vehicle's scenario has the default and sees none).
    if (m.vehicle_id > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max()))
      return Error{dds::describe(m) + ".vehicle_id", "above 2^31 - 1"};
    mission->exec->set_fleet(static_cast<std::int32_t>(m.vehicle_id), scenario->separation_m);
    mission->key_nodes.resize(static_cast<std::size_t>(c.max_key_nodes));
    mission->period_ns = to_ns(c.idwa.control_period_s);
    return Built{std::move(mission), std::move(*scenario)};
  } catch (const std::exception& e) {
    return Error{dds::describe(m), std::string("could not build the mission: ") + e.what()};
  }
}

}  // namespace

Result<std::unique_ptr<Mission>> build_mission(const hexnav_msg_MissionRequest& m) {
  Result<Built> b = build(m);
  if (!b) return b.error();
  return std::move(b->mission);
}

std::string describe_accepted(const hexnav_msg_MissionRequest& m, const Mission& mission, const Scenario& scenario) {
  const Grid& g = scenario.map.grid();
  return fmt::format("mission {} accepted ({}: {}x{} {}, {:g} m, {} uav overrides, control period {:g} s)", m.mission_id,
                     scenario.name, g.rows(), g.cols(), g.layout() == Layout::hex ? "hex" : "square8", g.spacing_m(),
                     scenario.uav.size(), mission.config.idwa.control_period_s);
}

Supervisor::Supervisor(std::uint32_t vehicle_id, MissionChannel& channel, EventRing& events, std::shared_ptr<spdlog::logger> log)
    : vehicle_id_(vehicle_id), channel_(channel), events_(events), log_(std::move(log)) {}

bool Supervisor::offer(const hexnav_msg_MissionRequest& m, bool valid) {
  if (!valid || m.vehicle_id != vehicle_id_) return false;
  if (mission_seen_ && m.mission_id == last_mission_seen_) return false;  // the same mission again
  mission_seen_ = true;
  last_mission_seen_ = m.mission_id;
  Result<Built> built = build(m);
  if (!built) {
    const std::string text = built.error().to_string();
    channel_.rejected.fetch_add(1, std::memory_order_relaxed);
    auto note = std::make_unique<ErrorNote>();
    note->text.add(text);
    channel_.rejections.post(std::move(note));  // a note not yet taken is replaced: the newest matters
    say(spdlog::level::warn, fmt::format("mission {} rejected, the current mission continues: {}", m.mission_id, text));
    return false;
  }
  std::string what = describe_accepted(m, *built->mission, built->scenario);
  if (std::unique_ptr<Mission> replaced = channel_.missions.post(std::move(built->mission))) {
    what += fmt::format("; mission {} replaced before it flew", replaced->mission_id);
  }
  say(spdlog::level::info, what);
  return true;
}

void Supervisor::collect() {
  channel_.missions.collect();
  channel_.rejections.collect();
}

void Supervisor::say(spdlog::level::level_enum level, const std::string& s) {
  if (log_) log_->log(level, s);
}

void Supervisor::line(spdlog::level::level_enum level, const std::string& s) {
  if (!log_) return;
  if (lines_in_window_ >= kLinesPerSecond) {
    ++suppressed_;
    return;
  }
  ++lines_in_window_;
  log_->log(level, s);
}

void Supervisor::log(const Telemetry& t, std::int64_t now_ns) {
  if (now_ns - window_start_ns_ >= kSecond_ns) {
    if (suppressed_ > 0) say(spdlog::level::warn, fmt::format("{} log lines suppressed (rate limit)", suppressed_));
    window_start_ns_ = now_ns;
    lines_in_window_ = 0;
    suppressed_ = 0;
  }
  LoopEvent e;
  while (events_.pop(e)) line(is_warning(e) ? spdlog::level::warn : spdlog::level::info, describe(e));

  // Rejections by counter deltas, at most one line per kind per second.
  struct Kind {
    std::uint64_t now;
    std::uint64_t* logged;
    const char* what;
    const ErrorText* last;
  };
  const Kind kinds[3] = {{t.counters.rejected_states, &logged_.counters.rejected_states, "vehicle states", &t.last_state_error},
                         {t.counters.rejected_paths, &logged_.counters.rejected_paths, "global paths", &t.last_path_error},
                         {t.counters.rejected_threats, &logged_.counters.rejected_threats, "threat reports", &t.last_threat_error}};
  for (int i = 0; i < 3; ++i) {
    const Kind& k = kinds[i];
    if (k.now == *k.logged || now_ns - last_rejection_log_ns_[i] < kSecond_ns) continue;
    line(spdlog::level::warn, fmt::format("{} {} rejected ({} in all); last: {}", k.now - *k.logged, k.what, k.now, k.last->view()));
    *k.logged = k.now;
    last_rejection_log_ns_[i] = now_ns;
  }
  if (t.overruns != logged_.overruns) {
    line(spdlog::level::warn, fmt::format("{} overruns ({} in all, {} releases skipped)", t.overruns - logged_.overruns, t.overruns,
                                          t.skipped_releases));
    logged_.overruns = t.overruns;
  }
  if (t.write_errors != logged_.write_errors) {
    line(spdlog::level::warn, fmt::format("{} DDS writes failed ({} in all)", t.write_errors - logged_.write_errors, t.write_errors));
    logged_.write_errors = t.write_errors;
  }
  if (t.events_dropped != logged_.events_dropped) {
    line(spdlog::level::warn, fmt::format("{} loop events dropped (log ring full)", t.events_dropped - logged_.events_dropped));
    logged_.events_dropped = t.events_dropped;
  }
}

}  // namespace hexnav::executive::adapter
