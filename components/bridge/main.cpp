// hexnav-bridge: the flight seen from outside (docs/bridge.md). A read-only DDS participant (the
// observer role when secured) serving the Foxglove WebSocket protocol and hexnav's live page on
// one port; optionally recording every topic into an MCAP file. Exit status: 0 after
// SIGINT/SIGTERM or --exit-after, 1 when DDS or the port cannot be set up, 2 for a bad command line.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hexnav/bridge/bridge_service.hpp"
#include "hexnav/bridge/options.hpp"
#include "hexnav/common/cli11.hpp"
#include "hexnav/common/stop_signals.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/log/log.hpp"
#include "server/server.hpp"

namespace hexnav::bridge {
std::string_view page_html();  // web/index.html, embedded at build time
}

int main(int argc, char** argv) {
  CLI::App app{"hexnav-bridge: the flight live in Foxglove and in a browser, and recorded as MCAP (docs/bridge.md)."};
  // The numeric options (--domain, --port, --queue, --status-period, --exit-after): their
  // ranges, defaults and help from the bridge's table (bridge_params()).
  hexnav::bridge::ProgramOptions options;
  hexnav::bridge::add_cli_options(app, options);
  const hexnav::bridge::BridgeOptions& bo = options.bridge;
  const hexnav::bridge::ServerOptions& so = options.server;
  const double& exit_after_s = options.exit_after_s;  // references: set by the parse below
  const double& status_period_s = options.status_period_s;
  hexnav::log::Options log_options;
  hexnav::log::add_cli_options(app, log_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  hexnav::log::setup(log_options);
  const auto log = hexnav::log::logger("hexnav-bridge");
  if (const hexnav::Result<void> ok = options.validate(); !ok.ok()) {
    log->error("{}", ok.error().to_string());
    return 2;
  }
  const hexnav::Result<std::string> security_banner = hexnav::dds::setup_security(options.security, options.plain, {"observer"});
  if (!security_banner) {
    log->error("{}", security_banner.error().to_string());
    return 2;
  }
  log->info("{}", *security_banner);
  const hexnav::StopSignals stop_signals;
  std::optional<hexnav::dds::Domain> dds_domain;
  try {
    dds_domain = hexnav::dds::open_domain(bo.domain);
  } catch (const hexnav::dds::DdsError& e) {  // the Domain owns what it opens: a DDS entity throws
    log->error("set-up failed: {}", e.what());
    return 1;
  }
  hexnav::Result<std::unique_ptr<hexnav::bridge::BridgeService>> opened = hexnav::bridge::BridgeService::open(bo);
  if (!opened) {
    log->error("set-up failed: {}", opened.error().to_string());
    return 1;
  }
  const std::unique_ptr<hexnav::bridge::BridgeService> service = std::move(*opened);
  for (const auto& s : service->skipped()) log->warn("not read (not permitted?): {}", s);
  hexnav::Result<std::unique_ptr<hexnav::bridge::Server>> started =
      hexnav::bridge::Server::start(service->hub(), so, std::string(hexnav::bridge::page_html()));
  if (!started) {
    log->error("set-up failed: {}", started.error().to_string());
    return 1;
  }
  const std::unique_ptr<hexnav::bridge::Server> server = std::move(*started);
  log->info("domain {} ({}); ws://{}:{} ({}), page http://{}:{}/; {} channels{}", bo.domain, hexnav::dds::config_description(),
            so.bind, server->port(), hexnav::bridge::kSubprotocol, so.bind, server->port(), service->hub().channels().size(),
            bo.record.empty() ? "" : ", recording into " + bo.record);
  const auto status = [&] {
    const auto c = service->counters();
    auto& hub = service->hub();
    log->info("status: {} clients, {} DDS samples ({} recorded), {} messages published, {} frames dropped for slow clients, "
              "{} samples rejected{}",
              hub.clients(), c.samples, c.recorded, hub.published(), hub.dropped_total(), c.rejected,
              c.last_error.empty() ? "" : " (last: " + c.last_error + ")");
  };
  double waited = 0.0;
  int sig = 0;
  for (;;) {
    double step = status_period_s > 0 ? status_period_s : 3600.0;
    if (exit_after_s > 0) step = std::min(step, exit_after_s - waited);
    sig = stop_signals.wait(step);
    waited += step;
    if (sig != 0 || (exit_after_s > 0 && waited >= exit_after_s - 1e-9)) break;
    if (status_period_s > 0) status();
  }
  log->info("{}, stopping", sig != 0 ? hexnav::StopSignals::name(sig) : "--exit-after reached");
  hexnav::StopSignals::exit_watchdog(10.0, "hexnav-bridge", 0);
  server->stop();
  const hexnav::Result<void> stopped = service->stop();
  status();
  if (!stopped.ok()) {
    log->error("--record: {}", stopped.error().to_string());
    return 1;
  }
  return 0;
}
