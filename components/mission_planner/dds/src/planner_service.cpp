// Over 500 lines on purpose: the service is one unit (its two threads share the slots under one
// mutex, and every rule of docs/mission-planner.md#the-dds-service-hexnav-mission-planner is here).
#include "hexnav/mission_planner/adapter/planner_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "hexnav/common/param_table.hpp"
#include "hexnav/log/log.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/mission_planner/adapter/conversions.hpp"

namespace hexnav::planner::adapter {

using hexnav::dds::Sample;
namespace profile = hexnav::dds::profile;

namespace {

constexpr dds_attach_t kMissionToken = 1;
constexpr dds_attach_t kReplanToken = 2;
constexpr dds_attach_t kStopToken = 3;

std::string fixed(double x, int decimals) { return fmt::format("{:.{}f}", x, decimals); }

std::string answer_who(const Answer& a) {
  return "global_path(vehicle " + std::to_string(a.vehicle_id) + ", mission " + std::to_string(a.mission_id) + ", plan " +
         std::to_string(a.plan_id) + ")";
}

// A planned answer (a path or no path; rejections are logged by reject()):
// "global_path(vehicle 1, mission 7, plan 1): PLAN_OK, cost 41.642, 33.00 km, 34 cells, 11 key
// nodes, icaco seed 42, 8.1 ms"
std::string answer_line(const Answer& a, const hexnav_msg_GlobalPath& p) {
  std::string s = answer_who(a) + ": " + std::string(to_string(a.status));
  if (a.status == AnswerStatus::ok) {
    s += ", cost " + fixed(p.cost, 3) + ", " + fixed(p.length_km, 2) + " km, " + std::to_string(p.cells._length) + " cells, " +
         std::to_string(p.key_node_cells._length) + " key nodes";
    if (a.gap_pct) s += ", gap " + fixed(*a.gap_pct, 2) + " %";
    if (a.deadline_hit) s += " at the deadline";
    if (!a.flown.empty()) s += ", flies " + a.flown + " (" + a.flown_why + ")";
  } else {
    s += " (" + a.reason + ")";
  }
  return s + ", " + std::string(a.algorithm ? to_string(*a.algorithm) : "?") + " seed " + std::to_string(a.seed) + ", " +
         fixed(a.runtime_ms, 1) + " ms";
}

// The worker must outlive any one request: a map too big for memory (a 4096 x 4096 field form
// on a small machine) becomes that request's answer, not the end of the service.
Result<Mission> parse_guarded(const hexnav_msg_MissionRequest& r, double default_replan_deadline_ms) {
  try {
    return mission_from_request(r, default_replan_deadline_ms);
  } catch (const std::exception& e) {
    return Error{hexnav::dds::describe(r), std::string("cannot be taken in: ") + e.what()};
  }
}

// `graph`: the mission's kept cell graph; built here (inside the guard: a map too big for memory
// becomes this answer) when null.
Answer plan_guarded(const Mission& m, const Replan* replan, const std::atomic<bool>* cancel,
                    std::shared_ptr<const CellGraph>& graph) {
  try {
    if (!graph) graph = mission_graph(m);
    return replan != nullptr ? answer_replan(m, *replan, cancel, graph.get()) : answer_mission(m, cancel, graph.get());
  } catch (const std::exception& e) {
    Answer a;
    a.vehicle_id = m.vehicle_id;
    a.mission_id = m.mission_id;
    a.plan_id = replan != nullptr ? replan->plan_id() : 1;
    a.status = AnswerStatus::no_path;
    a.reason = std::string("the planner failed: ") + e.what();
    a.algorithm = m.algorithm;
    a.seed = replan != nullptr ? replan->seed(m) : m.plan_seed();
    return a;
  }
}

PlannerServiceOptions validated(PlannerServiceOptions o) {
  // For the constructor, the RAII owner of the service's DDS entities (it cannot return a
  // Result): options that do not validate (main checks them first and exits 2) are a caller's bug.
  if (const Result<void> ok = o.validate(); !ok.ok()) throw std::invalid_argument("planner service options: " + ok.error().to_string());
  return o;
}

}  // namespace

void log_to_spdlog(LogLevel level, const std::string& line) {
  // spdlog's stderr sink is thread-safe: lines from the two threads never interleave.
  static const std::shared_ptr<spdlog::logger> logger = hexnav::log::logger("hexnav-mission-planner");
  logger->log(level == LogLevel::error ? spdlog::level::err : spdlog::level::info, "{}", line);
}

const params::Table<PlannerServiceOptions>& planner_service_params() {
  using params::Range;
  using O = PlannerServiceOptions;
  static const params::Table<PlannerServiceOptions> table = [] {
    params::Table<O> t("planner_service");
    t.add("domain_id", "", &O::domain_id, Range::closed(0, 230).or_off(DDS_DOMAIN_DEFAULT, "Cyclone's default"), "ours",
          "DDS domain id").flag("--domain");
    t.add("planner_id", "", &O::planner_id, Range::closed(0, 4294967295.0), "ours",
          "PlannerStatus.planner_id (the key of this planner's status)").flag("--planner-id");
    t.add("status_period_s", "s", &O::status_period_s, Range::closed(0.01, 3600), "ours",
          "seconds between PlannerStatus samples (they also go out on every change)").flag("--status-period");
    t.add("max_vehicles", "", &O::max_vehicles, Range::closed(1, 65536), "ours",
          "vehicles served at once; a request needing a slot beyond them is rejected naming the limit").flag("--max-vehicles");
    t.add("replan_deadline_ms", "ms", &O::replan_deadline_ms, Range::at_least(1).or_off(0, "none"), "ours",
          "wall-clock budget of an ICACO replan (the best path by then, with its gap to the optimum) for missions whose "
          "request leaves replan_deadline_ms 0")
        .flag("--replan-deadline-ms");
    t.add("max_gap_pct", "%", &O::max_gap_pct, Range::closed(0, 1e6), "ours",
          "ICACO's plan flies when its certified gap to the exact optimum is at most this, else the exact fewest-turn path "
          "(1: ICACO's misses are mostly 0.1-1.5 %, about what IDWA's flight changes F by anyway)")
        .flag("--max-gap-pct");
    t.add("exit_after_s", "s", &O::exit_after_s, Range::left_open(0, 1e9).or_off(0, "until SIGINT/SIGTERM"), "ours",
          "stop after this many wall seconds (hexnav-mission-planner exits 0)")
        .flag("--exit-after");
    t.rule([](const O& o) -> Result<void> {
      if (!o.log) return Error{"log", "must be set"};
      return {};
    });
    return t;
  }();
  return table;
}

Result<void> PlannerServiceOptions::validate() const { return planner_service_params().validate(*this); }

// The latest replan request of the vehicle's current mission (or of a mission that has not
// arrived yet), its fields already checked: an error is answered PLAN_REJECTED in its turn.
struct PlannerService::PendingReplan {
  std::uint64_t mission_id = 0;
  std::uint32_t request_id = 0;
  Result<Replan> replan;
};

struct PlannerService::Slot {
  // The latest MissionRequest names the vehicle's mission, good or bad: after a restart only it
  // is on the topic, so the planner's view must not depend on what came before it.
  std::uint64_t mission_id = 0;
  std::unique_ptr<Sample<hexnav_msg_MissionRequest>> raw;  // received, not parsed yet (the worker parses)
  std::shared_ptr<const Mission> mission;                  // parsed and accepted
  // mission's cell graph (mission_graph), built by its first answer and kept for its replans;
  // reset when another mission is accepted. Worker thread only.
  std::shared_ptr<const CellGraph> graph;
  bool rejected = false;                                   // the latest request was bad
  std::optional<PendingReplan> replan;
  std::uint32_t answered = 0;                              // highest plan_id written for mission_id
  bool queued = false;
};

PlannerService::PlannerService(PlannerServiceOptions options)
    : options_(validated(std::move(options))),
      participant_(options_.domain_id),
      mission_topic_(participant_, profile::mission_request()),
      replan_topic_(participant_, profile::replan_request()),
      path_topic_(participant_, profile::global_path()),
      status_topic_(participant_, profile::planner_status()),
      mission_reader_(participant_, mission_topic_, profile::mission_request()),
      replan_reader_(participant_, replan_topic_, profile::replan_request(), hexnav::dds::any_partition(), replan_writers_),
      path_writer_(participant_, path_topic_, profile::global_path()),
      status_writer_(participant_, status_topic_, profile::planner_status()),
      stop_guard_(participant_),
      waitset_(participant_) {
  if (options_.ros2_names) ros2_status_.enable(participant_, profile::planner_status());
  waitset_.attach(mission_reader_.data_condition(), kMissionToken);
  waitset_.attach(replan_reader_.data_condition(), kReplanToken);
  waitset_.attach(stop_guard_.handle(), kStopToken);
  {
    std::lock_guard lk(mutex_);
    publish_status();
  }
  worker_thread_ = std::thread([this] { worker_loop(); });
  dds_thread_ = std::thread([this] { dds_loop(); });
}

PlannerService::~PlannerService() { stop(); }

void PlannerService::stop() {
  std::lock_guard sl(stop_mutex_);
  {
    std::lock_guard lk(mutex_);
    stopping_ = true;
    cancel_.store(true);
  }
  work_cv_.notify_all();
  stop_guard_.trigger();
  if (dds_thread_.joinable()) dds_thread_.join();
  if (worker_thread_.joinable()) worker_thread_.join();
}

PlannerCounters PlannerService::counters() const {
  std::lock_guard lk(mutex_);
  PlannerCounters c = counters_;
  c.slots = slots_.size();
  return c;
}

std::shared_ptr<PlannerService::Slot> PlannerService::slot_for(std::uint32_t vehicle_id) {
  const auto it = slots_.find(vehicle_id);
  if (it != slots_.end()) return it->second;
  if (slots_.size() >= static_cast<std::size_t>(options_.max_vehicles)) return nullptr;
  auto s = std::make_shared<Slot>();
  slots_.emplace(vehicle_id, s);
  return s;
}

std::string PlannerService::full_error(const std::string& who) const {
  return who + ": the planner serves at most " + std::to_string(options_.max_vehicles) +
         " vehicles (max_vehicles) and all are taken";
}

void PlannerService::on_mission_gone(std::uint32_t vehicle_id, dds_instance_state_t state) {
  const auto it = slots_.find(vehicle_id);
  if (it == slots_.end()) return;
  // A run for it is cancelled; the worker finds the slot gone and drops whatever it was doing.
  if (running_.active && running_.vehicle_id == vehicle_id) cancel_.store(true);
  slots_.erase(it);
  ++counters_.freed;
  info("mission_request(vehicle " + std::to_string(vehicle_id) + "): " +
       (state == DDS_IST_NOT_ALIVE_DISPOSED ? "disposed" : "no writers") + ", the vehicle's state freed");
  publish_status();
}

void PlannerService::info(const std::string& line) const {
  if (!options_.quiet) options_.log(LogLevel::info, line);
}

void PlannerService::reject(const std::string& error, std::optional<std::uint32_t> answered_plan_id) {
  ++counters_.rejected;
  counters_.last_error = error;
  options_.log(LogLevel::error, "rejected " + error +
                                    (answered_plan_id ? " (answered PLAN_REJECTED, plan " + std::to_string(*answered_plan_id) + ")"
                                                      : " (not answered)"));
  publish_status();
}

void PlannerService::publish_status() {
  hexnav_msg_PlannerStatus st{};
  st.planner_id = options_.planner_id;
  st.stamp_ns = dds_time();
  st.state = state_;
  st.vehicle_id = status_vehicle_;
  st.mission_id = status_mission_;
  st.plan_id = status_plan_id_;
  st.missions = counters_.missions;
  st.replans = counters_.replans;
  st.rejected = counters_.rejected;
  st.no_path = counters_.no_path;
  st.last_runtime_ms = last_runtime_ms_;
  hexnav::dds::set_bounded(st.last_error, counters_.last_error);
  hexnav::dds::set_bounded(st.last_flown, counters_.last_flown);
  hexnav::dds::set_bounded(st.last_flown_why, counters_.last_flown_why);
  const dds_return_t rc = status_writer_.write(st);
  if (rc < 0) options_.log(LogLevel::error, std::string("planner_status write failed: ") + dds_strretcode(rc));
  const dds_return_t rc2 = ros2_status_.write(st);
  if (rc2 < 0) options_.log(LogLevel::error, std::string("rt/hexnav/planner_status write failed: ") + dds_strretcode(rc2));
}

void PlannerService::publish(const Answer& a, const Mission* mission) {
  to_global_path(a, mission, dds_time(), *path_sample_);
  const dds_return_t rc = path_writer_.write(*path_sample_);
  if (rc < 0) {
    options_.log(LogLevel::error, answer_who(a) + ": write failed: " + dds_strretcode(rc));
    return;
  }
  ++counters_.answers;
  status_plan_id_ = a.plan_id;
  // A rejection is logged once, by reject(). A path that is not there is logged even when
  // quiet: someone is waiting for it.
  if (a.status == AnswerStatus::ok) {
    info(answer_line(a, *path_sample_));
  } else if (a.status == AnswerStatus::no_path) {
    options_.log(LogLevel::error, answer_line(a, *path_sample_));
  }
}

void PlannerService::enqueue(std::uint32_t vehicle_id) {
  Slot& s = *slots_.at(vehicle_id);
  if (s.queued) return;
  s.queued = true;
  queue_.push_back(vehicle_id);
  work_cv_.notify_one();
}

void PlannerService::cancel_running_if(std::uint32_t vehicle_id, std::uint64_t mission_id, std::uint32_t below_plan_id) {
  if (!running_.active || running_.vehicle_id != vehicle_id) return;
  if (running_.mission_id != mission_id || running_.plan_id < below_plan_id) cancel_.store(true);
}

void PlannerService::on_mission(std::unique_ptr<Sample<hexnav_msg_MissionRequest>> sample) {
  const hexnav_msg_MissionRequest& r = **sample;  // stays valid: the Sample moves into the slot by pointer
  const std::uint32_t vehicle = r.vehicle_id;
  const std::string who = hexnav::dds::describe(r);
  status_vehicle_ = vehicle;
  status_mission_ = r.mission_id;
  const std::shared_ptr<Slot> slot = slot_for(vehicle);
  if (!slot) {
    // No state for it: answered PLAN_REJECTED (plan 1), as a bad mission is.
    const std::string error = full_error(who);
    Answer a = rejection(vehicle, r.mission_id, 1, error);
    a.seed = r.seed;
    a.algorithm = algorithm_from_msg(r.algorithm);
    publish(a, nullptr);
    ++counters_.full;
    reject(error, 1);
    return;
  }
  Slot& s = *slot;
  if (r.mission_id != 0 && r.mission_id == s.mission_id && !s.rejected) {
    // The same mission again (a re-sent sample): it is planned or being planned already.
    info(who + ": already the current mission, ignored");
    return;
  }
  const std::string source = r.source != nullptr && *r.source != '\0' ? r.source : "";
  info(who + ": received (" + (source.empty() ? std::string() : source + ", ") + std::to_string(r.rows) + "x" + std::to_string(r.cols) +
       (r.fleet._length > 0 ? ", fleet of " + std::to_string(r.fleet._length) : std::string()) + ", seed " + std::to_string(r.seed) + ")");
  const std::uint64_t previous = s.mission_id;
  s.mission_id = r.mission_id;
  s.raw = std::move(sample);
  s.mission.reset();
  s.rejected = false;
  s.answered = 0;
  if (s.replan && s.replan->mission_id != s.mission_id) {
    // One held from before any mission arrived (a restart) that turns out not to be for this
    // one is a bad request; one of the previous mission is simply over.
    if (previous == 0 || s.replan->mission_id != previous) {
      hexnav_msg_ReplanRequest key{};
      key.vehicle_id = vehicle;
      key.mission_id = s.replan->mission_id;
      key.request_id = s.replan->request_id;
      reject(check_mission(key, s.mission_id)->to_string());
    }
    s.replan.reset();
  }
  cancel_running_if(vehicle, s.mission_id, std::numeric_limits<std::uint32_t>::max());
  enqueue(vehicle);
}

void PlannerService::on_replan(const hexnav_msg_ReplanRequest& r) {
  status_vehicle_ = r.vehicle_id;
  status_mission_ = r.mission_id;
  const std::string who = describe(r);
  if (r.request_id == 0 || r.request_id > kMaxRequestId) {
    // No GlobalPath for it: its plan_id (1 + request_id) would be plan 1's, or not fit. No state.
    reject(replan_from_request(r).error().to_string());
    return;
  }
  const std::shared_ptr<Slot> slot = slot_for(r.vehicle_id);
  if (!slot) {
    const std::string error = full_error(who);
    Answer a = rejection(r.vehicle_id, r.mission_id, r.request_id + 1, error);
    publish(a, nullptr);
    ++counters_.full;
    reject(error, r.request_id + 1);
    return;
  }
  Slot& s = *slot;
  if (s.mission_id == 0 && !s.rejected) {
    // A restarted planner may get the durable replan before the durable mission.
    s.replan = PendingReplan{r.mission_id, r.request_id, replan_from_request(r)};
    info(who + ": received before its mission, held");
    return;
  }
  if (auto e = check_mission(r, s.mission_id)) {
    // Not answered on global_path: its durable sample is the current mission's path, which a
    // late-joining executive must still find.
    reject(e->to_string());
    return;
  }
  if (s.rejected) {
    reject(who + ".mission_id: mission " + std::to_string(s.mission_id) + " was rejected");
    return;
  }
  const std::uint32_t plan_id = r.request_id + 1;
  if (plan_id <= s.answered || (s.replan && s.replan->request_id >= r.request_id)) {
    info(who + ": already answered or queued (plan " + std::to_string(std::max(s.answered, plan_id)) + "), ignored");
    return;
  }
  Result<Replan> replan = replan_from_request(r);
  if (replan) {
    info(who + ": received (" + std::string(to_string(replan->reason)) + ", from [" + fixed(replan->from_m.x, 1) + ", " +
         fixed(replan->from_m.y, 1) + "] m, " + std::to_string(replan->avoid.size()) +
         (replan->avoid.size() == 1 ? " disk" : " disks") + ", inflation " +
         fixed(replan->inflation_m, 1) + " m)");
  }
  s.replan = PendingReplan{r.mission_id, r.request_id, std::move(replan)};
  cancel_running_if(r.vehicle_id, s.mission_id, plan_id);
  enqueue(r.vehicle_id);
}

void PlannerService::dds_loop() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.status_period_s));
  auto next_status = std::chrono::steady_clock::now() + period;
  dds_attach_t tokens[3];
  const bool secured = hexnav::dds::credentials_in_use().has_value();
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    const auto wait = next_status > now ? next_status - now : std::chrono::steady_clock::duration::zero();
    const dds_return_t n = waitset_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count(), tokens, 3);
    if (n < 0) {
      options_.log(LogLevel::error, std::string("waitset: ") + dds_strretcode(n));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (stop_guard_.triggered()) return;

    bool took = false;
    for (;;) {
      // Each mission gets its own Sample: the worker parses it later, off this thread.
      auto sample = std::make_unique<Sample<hexnav_msg_MissionRequest>>();
      dds_sample_info_t info;
      if (mission_reader_.take_one(*sample, info) <= 0) break;
      // Not-alive notices: the mission disposed (it ended) or its writer gone frees the
      // vehicle's slot (the key is in the invalid sample).
      if (!info.valid_data) {
        if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED || info.instance_state == DDS_IST_NOT_ALIVE_NO_WRITERS) {
          took = true;
          std::lock_guard lk(mutex_);
          on_mission_gone((**sample).vehicle_id, info.instance_state);
        }
        continue;
      }
      took = true;
      std::lock_guard lk(mutex_);
      on_mission(std::move(sample));
    }
    replan_reader_.take_each([&](const hexnav_msg_ReplanRequest& r, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      took = true;
      std::lock_guard lk(mutex_);
      // Secured, only vehicle N's executive (a writer in partition v<N>) may ask for vehicle N.
      if (secured && !replan_writers_.writer_in(info, hexnav::dds::WriterPartitions::Prefix::vehicle, r.vehicle_id)) {
        const bool unknown = replan_writers_.check(info, hexnav::dds::WriterPartitions::Prefix::vehicle, r.vehicle_id) ==
                             hexnav::dds::WriterPartitions::Verdict::unknown;
        reject("replan_request(vehicle " + std::to_string(r.vehicle_id) + ", request " + std::to_string(r.request_id) +
               (unknown ? std::string("): its writer is not resolved (its partitions not known); rejected")
                        : "): its writer is not in partition v" + std::to_string(r.vehicle_id) +
                              ": its permissions do not let it speak for that vehicle (forged)"));
        return;
      }
      on_replan(r);
    });

    // A batch of requests changes the status (the latest vehicle and mission); otherwise it
    // goes out once a period. Either way the next periodic one is a period later.
    const auto t = std::chrono::steady_clock::now();
    if (took || t >= next_status) {
      std::lock_guard lk(mutex_);
      publish_status();
      next_status = t + period;
    }
  }
}

void PlannerService::worker_loop() {
  std::unique_lock lk(mutex_);
  for (;;) {
    work_cv_.wait(lk, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const std::uint32_t vehicle = queue_.front();
    queue_.pop_front();
    const auto found = slots_.find(vehicle);
    if (found == slots_.end()) continue;  // freed since it was queued
    const std::shared_ptr<Slot> slot = found->second;  // kept across the unlocks below
    const auto freed = [&] {
      const auto it = slots_.find(vehicle);
      return it == slots_.end() || it->second != slot;
    };
    Slot& s = *slot;
    s.queued = false;

    if (s.raw) {
      auto raw = std::move(s.raw);
      const std::uint64_t mission_id = s.mission_id;
      lk.unlock();
      Result<Mission> parsed = parse_guarded(**raw, options_.replan_deadline_ms);
      if (parsed) parsed->max_gap_pct = options_.max_gap_pct;
      lk.lock();
      if (stopping_) return;
      if (freed()) continue;                               // the mission ended while parsing
      if (s.mission_id != mission_id || s.raw) continue;  // superseded while parsing: queued again
      if (!parsed) {
        s.rejected = true;
        s.answered = 1;
        const std::string error = parsed.error().to_string();
        Answer a = rejection(vehicle, mission_id, 1, error);
        a.seed = (**raw).seed;
        a.algorithm = algorithm_from_msg((**raw).algorithm);
        settled_state_ = state_ = hexnav_msg_PLANNER_FAILED;
        publish(a, nullptr);
        reject(error, 1);
        if (s.replan) {
          hexnav_msg_ReplanRequest key{};
          key.vehicle_id = vehicle;
          key.mission_id = s.replan->mission_id;
          key.request_id = s.replan->request_id;
          reject(describe(key) + ".mission_id: mission " + std::to_string(mission_id) + " was rejected");
          s.replan.reset();
        }
        continue;
      }
      ++counters_.missions;
      const Scenario& sc = parsed->scenario;
      info(hexnav::dds::describe(**raw) + ": accepted (" + std::to_string(sc.map.grid().rows()) + "x" +
           std::to_string(sc.map.grid().cols()) + " " + std::string(to_string(sc.map.grid().layout())) + ", start " +
           to_string(sc.start) + ", goal " + to_string(sc.goal) + ", " + std::string(to_string(parsed->algorithm)) + ", replans " +
           (parsed->replan_deadline_ms > 0.0 ? "within " + fmt::format("{:g}", parsed->replan_deadline_ms) + " ms" : std::string("without a deadline")) + ")");
      s.mission = std::make_shared<const Mission>(std::move(*parsed));
      s.graph.reset();  // the graph was the previous mission's map and threats
      publish_status();
    }
    if (!s.mission) continue;

    // What is owed: the latest replan when it is not answered yet, else plan 1 once.
    std::optional<Replan> replan;
    std::uint32_t plan_id = 1;
    if (s.replan && s.replan->request_id + 1 > s.answered) {
      plan_id = s.replan->request_id + 1;
      if (!s.replan->replan) {
        const std::string error = s.replan->replan.error().to_string();
        Answer a = rejection(vehicle, s.mission_id, plan_id, error);
        a.algorithm = s.mission->algorithm;
        a.seed = s.mission->plan_seed() + s.replan->request_id;
        s.answered = plan_id;
        settled_state_ = state_ = hexnav_msg_PLANNER_FAILED;
        publish(a, s.mission.get());
        reject(error, plan_id);
        continue;
      }
      replan = *s.replan->replan;
    } else if (s.answered != 0) {
      continue;
    }

    const std::shared_ptr<const Mission> mission = s.mission;
    running_ = {true, vehicle, mission->mission_id, plan_id};
    cancel_.store(false);
    state_ = hexnav_msg_PLANNER_PLANNING;
    status_vehicle_ = vehicle;
    status_mission_ = mission->mission_id;
    publish_status();
    std::shared_ptr<const CellGraph> graph = s.graph;
    lk.unlock();
    const Answer a = plan_guarded(*mission, replan ? &*replan : nullptr, &cancel_, graph);
    lk.lock();
    if (s.mission == mission) s.graph = std::move(graph);  // kept for the mission's next replan
    running_.active = false;
    if (stopping_) return;
    if (freed()) {
      // The vehicle's mission ended while it was planned: nobody waits for the answer.
      ++counters_.cancelled;
      state_ = settled_state_;
      publish_status();
      continue;
    }
    if (a.cancelled || s.mission != mission) {
      // Superseded: the newer request is queued already.
      ++counters_.cancelled;
      state_ = settled_state_;
      publish_status();
      continue;
    }
    s.answered = a.plan_id;
    if (replan) ++counters_.replans;
    last_runtime_ms_ = a.runtime_ms;
    if (a.status == AnswerStatus::no_path) {
      ++counters_.no_path;
      counters_.last_error = answer_who(a) + ": " + a.reason;
    }
    if (a.status == AnswerStatus::ok) {
      counters_.last_flown = a.flown;
      counters_.last_flown_why = a.flown_why;
    }
    settled_state_ = state_ = a.status == AnswerStatus::ok ? hexnav_msg_PLANNER_READY : hexnav_msg_PLANNER_FAILED;
    publish(a, mission.get());
    publish_status();
  }
}

}  // namespace hexnav::planner::adapter
