// `hexnav mission`: the same flight as `hexnav fly`, flown by the DDS flight system as three
// processes (docs/cli.md#hexnav-mission, docs/hil-sim.md).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "hexnav/common/child_process.hpp"
#include "hexnav/common/param_cli.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/bridge/recorder.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/executive/executive.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct MissionOptions {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string out;
  bool realtime = false;
  double speed = 1.0;
  int domain = 0;
  std::string algo = "icaco";
  double timeout_s = 0.0;
  bool keep_logs = false;
  bool secure = false;     // --secure [DIR], or neither --plain nor HEXNAV_PLAIN=1 (secured by default)
  std::string secure_dir;  // empty when secure: throw-away credentials for this run
  bool plain = false;      // --plain: without DDS Security
  int loss_permille = 0;   // --loss: injected packet loss, built-in loopback config only
  bool ros2_names = false; // --ros2-names to all three services
  double replan_deadline_ms = 0.0;  // MissionRequest.replan_deadline_ms (0: the planner's default)
  std::string record;      // --record FILE.mcap: every topic, recorded (docs/recording.md)
};

std::atomic<int> g_signal{0};
extern "C" void on_mission_signal(int sig) { g_signal.store(sig); }

// One of the three processes, started by hexnav::ChildProcess (stdin from /dev/null, output
// into its log file or, when log is empty, the parent's; default signal handling).
class Child {
 public:
  // Starts it: the Child, or the io Error "cannot start EXE: REASON".
  static Result<std::unique_ptr<Child>> start(std::string name, const fs::path& exe, const std::vector<std::string>& args,
                                              const fs::path& log) {
    ChildProcess::Options o;
    o.args = args;
    o.out = log;
    Result<std::unique_ptr<ChildProcess>> p = ChildProcess::start(exe, o);
    if (!p) return p.error();
    return std::unique_ptr<Child>(new Child(std::move(name), std::move(*p)));
  }

  const std::string& name() const { return name_; }
  pid_t pid() const { return proc_->pid(); }
  bool running() { return proc_->running(); }
  // The exit status: the code, or 128 + the signal that ended it.
  std::optional<int> status() { return proc_->status(); }
  std::optional<int> wait_exit(Clock::duration timeout) {
    return proc_->wait_exit(std::chrono::duration_cast<std::chrono::milliseconds>(timeout));
  }
  void signal(int sig) { proc_->signal(sig); }
  // SIGTERM, 5 s, then SIGKILL (said on stderr). The exit status.
  std::optional<int> stop() {
    const auto st = proc_->stop(std::chrono::seconds(5));
    if (proc_->killed())
      std::fprintf(stderr, "hexnav mission: %s (pid %d) did not stop within 5 s of SIGTERM: killed\n", name_.c_str(),
                   static_cast<int>(proc_->pid()));
    return st;
  }

 private:
  Child(std::string name, std::unique_ptr<ChildProcess> proc) : name_(std::move(name)), proc_(std::move(proc)) {}

  std::string name_;
  std::unique_ptr<ChildProcess> proc_;
};

// Where the services are: beside this executable, or in $HEXNAV_BIN_DIR.
fs::path bin_dir() {
  if (const char* d = std::getenv("HEXNAV_BIN_DIR"); d != nullptr && *d != '\0') return d;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

// The roles of the services in a credentials directory (deploy/security/make-credentials.sh):
// the planner, one executive per vehicle, the simulator as its first vehicle's sim role.
std::vector<std::string> mission_roles(const std::vector<int>& vehicle_ids) {
  std::vector<std::string> r{"mission-planner"};
  for (int id : vehicle_ids) r.push_back("executive-" + std::to_string(id));
  r.push_back("sim-" + std::to_string(vehicle_ids.front()));
  return r;
}

// Secured without DIR: credentials made for this run only (one day), removed afterwards.
struct ThrowAwayCredentials {
  fs::path dir;
  ~ThrowAwayCredentials() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

// The role `hexnav mission --record` records with when secured: it may only read.
constexpr const char* kRecorderRole = "observer";

Result<void> make_credentials(const fs::path& bin, const fs::path& dir, const std::vector<std::string>& roles) {
  const fs::path script = bin / "hexnav-make-credentials";
  if (::access(script.c_str(), X_OK) != 0)
    return Error{"", "cannot find " + script.string() + " (deploy/security/make-credentials.sh, copied there by the build)", ErrorKind::not_found};
  std::string names;
  for (const std::string& r : roles) names += (names.empty() ? "" : " ") + r;
  ChildProcess::Options po;
  po.args = {"--out", dir.string(), "--days", "1", "--quiet", "--roles", names};
  Result<std::unique_ptr<ChildProcess>> p = ChildProcess::start(script, po);
  if (!p) return p.error();
  const auto st = (*p)->wait_exit(std::chrono::milliseconds(120000));
  if (!st || *st != 0) return Error{"", "could not make throw-away credentials in " + dir.string() + " with " + script.string(), ErrorKind::io};
  return {};
}

Result<int> run_mission(const MissionOptions& o) {
  // A scenario error is reported before anything starts (the simulator would report the same).
  const Result<Scenario> s = load_scenario(o.scenario);
  if (!s) {
    std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
    return kExitBadInput;
  }
  // One executive per vehicle: a fleet's ids, or vehicle 1.
  std::vector<int> vehicle_ids;
  for (const FleetVehicle& v : s->vehicles) vehicle_ids.push_back(v.id);
  if (vehicle_ids.empty()) vehicle_ids.push_back(1);
  if (const auto exec = executive::ExecutiveConfig::from_overrides(s->uav, s->source); !exec) {
    std::fprintf(stderr, "%s\n", exec.error().to_string().c_str());
    return kExitBadInput;
  } else if (const auto truth = true_vehicle_limits(*s, exec->limits); !truth) {
    std::fprintf(stderr, "%s\n", truth.error().to_string().c_str());
    return kExitBadInput;
  }
  const fs::path out = o.out.empty() ? fs::path("out") / ("mission-" + s->name) : fs::path(o.out);
  if (fs::exists(out) && !fs::is_directory(out)) return Error{"", "--out " + out.string() + " exists and is not a directory"};

  const fs::path bin = bin_dir();
  const char* names[] = {"hexnav-mission-planner", "hexnav-executive", "hexnav-sim"};
  for (const char* n : names) {
    if (::access((bin / n).c_str(), X_OK) != 0)
      return Error{"", "cannot find " + (bin / n).string() + " (build it beside hexnav, or set HEXNAV_BIN_DIR)", ErrorKind::not_found};
  }
  // Secured: every service gets its role's directory, checked here first (each service checks
  // it again and refuses to start on a fault, exit status 2).
  ThrowAwayCredentials throw_away;
  fs::path credentials;
  const std::vector<std::string> roles = mission_roles(vehicle_ids);
  if (o.secure) {
    if (o.secure_dir.empty()) {
      std::string tmpl = (fs::temp_directory_path() / "hexnav-secure-XXXXXX").string();
      if (::mkdtemp(tmpl.data()) == nullptr) return Error{"", "cannot create a temporary directory for credentials", ErrorKind::io};
      throw_away.dir = tmpl;
      std::vector<std::string> made = roles;
      if (!o.record.empty()) made.push_back(kRecorderRole);
      if (Result<void> made_ok = make_credentials(bin, throw_away.dir, made); !made_ok.ok()) return made_ok.error();
      credentials = throw_away.dir;
    } else {
      credentials = o.secure_dir;
    }
    for (const std::string& role : roles) {
      const Result<dds::Credentials> c = dds::check_credentials(credentials / role);
      if (!c) {
        std::fprintf(stderr, "hexnav mission: --secure: %s\n", c.error().to_string().c_str());
        return kExitBadInput;
      }
    }
  }
  // roles[i]: 0 the planner, 1.. the executives, last the simulator.
  const auto security_args = [&](std::size_t i) {
    return o.secure ? std::vector<std::string>{"--security", (credentials / roles[i]).string()} : std::vector<std::string>{"--plain"};
  };

  // Cyclone takes XML text in the variable as well as a file URI: without one, loopback only.
  // Injected loss: into the built-in loopback config, or after the user's config as a fragment
  // of its own (Cyclone reads a comma-separated list, the later over the earlier), so the user's
  // config is flown with loss as it stands; it drops only what the three services send.
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const bool uri_set = uri != nullptr && *uri != '\0';
  if (o.loss_permille > 0) {
    const Result<std::string> xml = uri_set ? dds::loss_fragment_xml(o.loss_permille) : dds::lossy_loopback_config_xml(32, o.loss_permille);
    if (!xml) {
      std::fprintf(stderr, "hexnav mission: --loss: %s\n", xml.error().to_string().c_str());
      return kExitBadInput;
    }
    if (uri_set) {
      std::fprintf(stderr, "hexnav mission: --loss %d: CYCLONEDDS_URI (%s) with Internal/Test/XmitLossiness %d added\n", o.loss_permille, uri,
                   o.loss_permille);
      ::setenv("CYCLONEDDS_URI", (std::string(uri) + "," + *xml).c_str(), 1);
    } else {
      ::setenv("CYCLONEDDS_URI", xml->c_str(), 1);
    }
  } else if (!uri_set) {
    ::setenv("CYCLONEDDS_URI", dds::loopback_config_xml().c_str(), 1);
  }

  const fs::path logs = out / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create the directory: %s\n", logs.string().c_str(), ec.message().c_str());
    return kExitBadInput;
  }

  struct sigaction sa {};
  sa.sa_handler = on_mission_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const std::string domain = std::to_string(o.domain);
  std::vector<std::string> mode_args;
  if (o.realtime) {
    mode_args = {"--realtime", "--speed", std::to_string(o.speed)};
  } else {
    mode_args = {"--lockstep"};
  }
  std::vector<std::string> exec_args{"--domain", domain};
  exec_args.insert(exec_args.end(), mode_args.begin(), mode_args.end());
  // Lockstep needs no real-time scheduling (the clock waits); real time asks for the executive's own default.
  if (!o.realtime) exec_args.insert(exec_args.end(), {"--rt-priority", "0", "--no-mlock"});
  std::vector<std::string> sim_args{o.scenario, "--seed", std::to_string(o.seed), "--out", out.string(), "--domain", domain,
                                    "--algo", o.algo};
  // The mission's own replan budget rides on its MissionRequest (only with --realtime: lockstep
  // replans have none, below).
  if (o.replan_deadline_ms != 0.0) {
    std::ostringstream ms;
    ms.precision(17);
    ms << o.replan_deadline_ms;
    sim_args.insert(sim_args.end(), {"--replan-deadline-ms", ms.str()});
  }
  sim_args.insert(sim_args.end(), mode_args.begin(), mode_args.end());
  // On a terminal the simulator's log lines and its progress line (simulated time, ETA) show
  // there; anything else (logs, pipes, the tests comparing outputs) gets neither.
  if (stderr_is_tty()) {
    sim_args.push_back("--progress");
  } else {
    sim_args.push_back("--quiet");
  }
  std::vector<std::string> planner_args{"--domain", domain};
  // Lockstep is deterministic (`hexnav fly`'s trajectory, byte for byte): no wall-clock cut of
  // a replan, whose answer would then depend on how fast the machine is. Real time keeps the
  // planner's anytime budget.
  if (!o.realtime) planner_args.insert(planner_args.end(), {"--replan-deadline-ms", "0"});
  if (o.ros2_names) {
    for (auto* v : {&planner_args, &exec_args, &sim_args}) v->push_back("--ros2-names");
  }
  for (auto* v : {&planner_args, &sim_args}) {
    const auto extra = security_args(v == &planner_args ? 0 : roles.size() - 1);
    v->insert(v->end(), extra.begin(), extra.end());
  }

  // --record: a read-only participant of this process records every topic from before the
  // services start (secured: the observer role) until the simulator's last clock.
  std::unique_ptr<bridge::MissionRecorder> recorder;
  if (!o.record.empty()) {
    std::optional<dds::Credentials> observer;
    if (o.secure) {
      Result<dds::Credentials> c = dds::check_credentials(credentials / kRecorderRole);
      if (!c) {
        std::fprintf(stderr, "hexnav mission: --record with --secure: %s\n", c.error().to_string().c_str());
        return kExitBadInput;
      }
      observer = std::move(*c);
    }
    auto r = bridge::MissionRecorder::start(o.domain, o.record, observer ? &*observer : nullptr);
    if (!r) {
      std::fprintf(stderr, "%s\n", r.error().to_string().c_str());
      return kExitBadInput;
    }
    recorder = std::move(*r);
  }

  std::vector<std::unique_ptr<Child>> services;
  std::vector<std::string> log_names{"planner.log"};
  // A service that cannot be started ends the mission here; those already started are stopped
  // (killed) as `services` goes.
  Result<std::unique_ptr<Child>> planner = Child::start("hexnav-mission-planner", bin / names[0], planner_args, logs / "planner.log");
  if (!planner) return planner.error();
  services.push_back(std::move(*planner));
  // A lone vehicle's executive logs to executive.log; a fleet's to executive-<id>.log each.
  std::string exec_pids;
  for (int id : vehicle_ids) {
    std::vector<std::string> args = exec_args;
    args.insert(args.end(), {"--vehicle-id", std::to_string(id)});
    const auto extra = security_args(services.size());  // executive k is roles[k]
    args.insert(args.end(), extra.begin(), extra.end());
    const std::string log_name = s->is_fleet() ? "executive-" + std::to_string(id) + ".log" : "executive.log";
    const std::string name = s->is_fleet() ? "hexnav-executive (vehicle " + std::to_string(id) + ")" : "hexnav-executive";
    Result<std::unique_ptr<Child>> executive = Child::start(name, bin / names[1], args, logs / log_name);
    if (!executive) return executive.error();
    services.push_back(std::move(*executive));
    log_names.push_back(log_name);
    exec_pids += (exec_pids.empty() ? "" : ", ") + std::to_string(static_cast<int>(services.back()->pid()));
  }
  Result<std::unique_ptr<Child>> sim_started = Child::start("hexnav-sim", bin / names[2], sim_args, {});
  if (!sim_started) return sim_started.error();
  Child& sim = **sim_started;
  const std::string loss =
      o.loss_permille > 0 ? ", " + fixed(o.loss_permille / 10.0, 1) + " % of every process's outgoing packets dropped" : std::string();
  const std::string execs = s->is_fleet() ? std::to_string(vehicle_ids.size()) + " hexnav-executive (pids " + exec_pids + ", one per vehicle"
                                          : "hexnav-executive (pid " + exec_pids;
  std::fprintf(stderr, "hexnav mission: hexnav-mission-planner (pid %d), %s, %s), hexnav-sim (pid %d) on DDS domain %s, %s%s\n",
               static_cast<int>(services[0]->pid()), execs.c_str(),
               o.realtime ? "real time" : "lockstep", static_cast<int>(sim.pid()), domain.c_str(),
               !o.secure ? "plain (no DDS Security)"
                         : ("secured with " + (throw_away.dir.empty() ? credentials.string() : "throw-away credentials")).c_str(),
               loss.c_str());

  // Wait for the simulator; stop it early when a service dies, on the overall timeout or a signal
  // (it then ends the mission "interrupted" and still writes what it recorded).
  const auto deadline = o.timeout_s > 0 ? std::optional(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                                            std::chrono::duration<double>(o.timeout_s)))
                                        : std::nullopt;
  std::string why_stopped;
  while (sim.running()) {
    if (g_signal.load() != 0) {
      why_stopped = g_signal.load() == SIGINT ? "interrupted (SIGINT)" : "interrupted (SIGTERM)";
    } else if (deadline && Clock::now() >= *deadline) {
      why_stopped = "the mission took longer than --timeout " + fixed(o.timeout_s, 0) + " s";
    } else {
      for (std::size_t i = 0; i < services.size(); ++i) {
        if (const auto st = services[i]->status()) {
          why_stopped = services[i]->name() + " exited early with status " + std::to_string(*st) + " (see " +
                        (logs / log_names[i]).string() + ")";
          break;
        }
      }
    }
    if (!why_stopped.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!why_stopped.empty()) {
    std::fprintf(stderr, "hexnav mission: %s; stopping hexnav-sim\n", why_stopped.c_str());
    sim.signal(SIGTERM);
    if (!sim.wait_exit(std::chrono::seconds(10))) {
      std::fprintf(stderr, "hexnav mission: hexnav-sim (pid %d) did not stop within 10 s of SIGTERM: killed\n", static_cast<int>(sim.pid()));
      sim.signal(SIGKILL);
      sim.wait_exit(std::chrono::seconds(5));
    }
  }
  const int sim_status = sim.status().value_or(1);
  if (recorder) {
    const auto r = recorder->finish(why_stopped.empty() ? 5.0 : 0.5);
    if (!r) {
      std::fprintf(stderr, "hexnav mission: --record: %s\n", r.error().to_string().c_str());
    } else {
      std::fprintf(stderr, "hexnav mission: recorded %llu messages into %s%s\n", static_cast<unsigned long long>(recorder->messages()),
                   o.record.c_str(), recorder->skipped().empty() ? "" : " (topics this role may not read were left out)");
    }
  }

  bool clean = true;
  // SIGTERM to every service at once, then each waited for: they stop side by side, not one
  // after another (a process's DDS teardown takes tens of ms).
  for (auto& c : services) c->signal(SIGTERM);
  for (auto& c : services) {
    auto st = c->wait_exit(std::chrono::seconds(5));
    if (!st) st = c->stop();
    if (!st || *st != 0) {
      clean = false;
      std::fprintf(stderr, "hexnav mission: %s exited with status %s (see %s)\n", c->name().c_str(),
                   st ? std::to_string(*st).c_str() : "unknown", logs.string().c_str());
    }
  }
  if (sim_status == kExitOk && why_stopped.empty() && clean && !o.keep_logs) fs::remove_all(logs, ec);
  if (!why_stopped.empty() && sim_status == kExitOk) return kExitNoPath;
  return sim_status;
}

}  // namespace

Command add_mission_command(CLI::App& app) {
  auto o = std::make_shared<MissionOptions>();
  CLI::App* sub = app.add_subcommand(
      "mission",
      "Fly the scenario with the DDS flight system: hexnav-mission-planner, hexnav-executive (one per vehicle of a fleet) and "
      "hexnav-sim as separate processes");
  sub->add_option("SCENARIO", o->scenario, "Scenario YAML file (docs/scenarios.md)")->required();
  sub->add_option("--seed", o->seed, "Seed of the global plan (replan k uses seed + k)")->capture_default_str();
  sub->add_option("--out", o->out, "Output directory (default out/mission-<scenario name>)");
  auto* rt = sub->add_flag("--realtime", o->realtime, "Real time (default: lockstep, the trajectory hexnav fly flies)");
  sub->add_option("--speed", o->speed, "Real time: simulated seconds per wall second")
      ->check(params::cli_check(hil::sim_params(), "speed"))
      ->needs(rt)
      ->capture_default_str();
  sub->add_option("--domain", o->domain, "DDS domain id of the three services")
      ->check(params::cli_check(hil::sim_params(), "domain"))
      ->capture_default_str();
  sub->add_option("--algo", o->algo, "Global planner: icaco | caco | exact")
      ->check(CLI::IsMember({"icaco", "caco", "exact"}))
      ->capture_default_str();
  sub->add_option("--replan-deadline-ms", o->replan_deadline_ms,
                  "Real time: wall-clock budget of each replan of this mission, ms (MissionRequest.replan_deadline_ms): "
                  "0 the planner's default (50 ms), -1 none, else (0, 3.6e6]; lockstep replans have none")
      ->check(params::cli_check(hil::sim_params(), "replan_deadline_ms"))
      ->needs(rt)
      ->capture_default_str();
  sub->add_option("--timeout", o->timeout_s, "Stop the mission after this many wall seconds (default: none)")
      ->check(CLI::Range(1.0, 1e7));
  auto* secure = sub->add_option("--secure", o->secure_dir,
                                  "Fly with DDS Security (the default): the credentials directory of make-credentials.sh (its "
                                  "mission-planner, executive-N per vehicle and sim-N of the first vehicle); without DIR, "
                                  "throw-away credentials for this run")
                      ->expected(0, 1);
  sub->add_flag("--plain", o->plain, "Fly without DDS Security (as HEXNAV_PLAIN=1 does); without it the mission is secured")
      ->excludes(secure);
  sub->add_option("--loss", o->loss_permille,
                  "Drop this many per mille of every DDS packet each service sends (Cyclone's Internal/Test/XmitLossiness), "
                  "added to CYCLONEDDS_URI's config when it is set, else to the built-in loopback config: for tests and benchmarks "
                  "(docs/dds.md)")
      ->check(CLI::Range(0, 500))
      ->capture_default_str();
  sub->add_flag("--ros2-names", o->ros2_names,
                "The services also publish status and state for ROS 2 (rt/hexnav/..., hexnav_msgs; docs/dds.md#ros-2-names)");
  sub->add_option("--record", o->record,
                  "Record every hexnav topic into FILE.mcap (raw CDR, omgidl schemas; Foxglove replays it; docs/recording.md)");
  sub->add_flag("--keep-logs", o->keep_logs, "Keep DIR/logs (the services' logs) after a clean run too");
  return {sub, [o, secure] {
            // Secured unless plain is asked for explicitly; --secure wins over HEXNAV_PLAIN=1.
            o->secure = secure->count() > 0 || !dds::plain_requested(o->plain);
            return run_mission(*o);
          }};
}

}  // namespace hexnav::cli
