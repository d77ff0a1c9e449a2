#include "hexnav/bridge/options.hpp"

#include <string>
#include <type_traits>
#include <utility>

#include "hexnav/common/param_cli.hpp"

namespace hexnav::bridge {

namespace {

using O = ProgramOptions;
using params::Range;

// A parameter of a struct inside ProgramOptions, reached through `outer`.
template <typename Inner, typename T>
params::Param<O> nested(Inner O::*outer, std::string name, std::string unit, T Inner::*member, Range range,
                        std::string description) {
  params::Param<O> p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.kind = std::is_same_v<T, bool> ? params::Kind::flag : std::is_integral_v<T> ? params::Kind::integer : params::Kind::real;
  p.range = std::move(range);
  p.source = "ours";
  p.description = std::move(description);
  const auto get = params::getter(member);
  const auto set = params::setter(member);
  p.get = [get, outer](const O& o) { return get(o.*outer); };
  p.set = [set, outer](O& o, double v) { set(o.*outer, v); };
  return p;
}

}  // namespace

const params::Table<ProgramOptions>& bridge_params() {
  static const params::Table<O> table = [] {
    params::Table<O> t("bridge");
    t.add(nested(&O::bridge, "domain", "", &BridgeOptions::domain, Range::closed(0, 230), "DDS domain id of the flight system"))
        .flag("--domain");
    t.add(nested(&O::server, "port", "", &ServerOptions::port, Range::closed(0, 65535),
                 "TCP port of the WebSocket and the page (0: any free one, logged)"))
        .flag("--port");
    t.add(nested(&O::server, "queue_frames", "", &ServerOptions::queue_frames, Range::closed(16, 1000000),
                 "frames queued per client before its oldest are dropped"))
        .flag("--queue");
    t.add("status_period_s", "s", &O::status_period_s, Range::left_open(0, 86400).or_off(0, "none"), "ours",
          "seconds between status log lines (clients, DDS samples, recorded, published, frames dropped)")
        .flag("--status-period");
    t.add("exit_after_s", "s", &O::exit_after_s, Range::left_open(0, 1e9).or_off(0, "until SIGINT/SIGTERM"), "ours",
          "exit 0 after this many wall seconds")
        .flag("--exit-after");
    // Not on the command line: for tests and embedders.
    t.add(nested(&O::bridge, "trail_points", "", &BridgeOptions::trail_points, Range::closed(1, 1000000),
                 "positions kept per vehicle in its trail (600: 60 s at 10 Hz)"));
    t.add(nested(&O::bridge, "trail_every", "", &BridgeOptions::trail_every, Range::closed(1, 1000000),
                 "vehicle states between trail updates"));
    return t;
  }();
  return table;
}

Result<void> ProgramOptions::validate() const { return bridge_params().validate(*this); }

void add_cli_options(CLI::App& app, ProgramOptions& o) {
  params::add_cli_options(app, bridge_params(), o);
  app.add_option("--bind", o.server.bind, "Address to listen on (loopback by default; 0.0.0.0 for every interface)")->capture_default_str();
  app.add_option("--record", o.bridge.record, "Record every hexnav topic it reads into FILE.mcap (docs/recording.md)");
  app.add_option("--scenario", o.bridge.scenario,
                 "Scenario file for the map when MissionRequest may not be read (the observer role of a secured system)");
  app.add_option("--security", o.security,
                 "DDS Security: the observer role's credentials directory (deploy/security/make-credentials.sh; default "
                 "$HEXNAV_SECURITY_DIR; neither: refused unless --plain)");
  app.add_flag("--plain", o.plain, "Run without DDS Security, asked for explicitly (as HEXNAV_PLAIN=1 does)");
}

}  // namespace hexnav::bridge
