#pragma once

// Logging for every hexnav process (services, simulator, CLI) through spdlog: levels, a
// timestamp on each line, and a sink that suits where the process runs:
//   terminal  stderr is a TTY: "2026-12-15 21:07:44.123 [hexnav-executive] warning: ...", coloured
//   journal   under systemd (JOURNAL_STREAM set): "<4>[hexnav-executive] ...": the syslog
//             priority prefix journald reads (its own timestamps), no colour
//   plain     anything else (log files, tests): the terminal format without colour
// Never log from a real-time thread: the executive's loop hands events to its supervisor thread,
// which logs them (docs/executive.md).

#include <memory>
#include <optional>
#include <spdlog/spdlog.h>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace hexnav::log {

enum class Sink { automatic, terminal, journal, plain };

struct Options {
  spdlog::level::level_enum level = spdlog::level::info;
  Sink sink = Sink::automatic;
};

// "trace", "debug", "info", "warning" (or "warn"), "error", "critical", "off"; nullopt otherwise.
std::optional<spdlog::level::level_enum> parse_level(std::string_view name);
// The names parse_level() takes, for help text: "trace|debug|info|warning|error|critical|off".
const char* level_names();
// Which sink `automatic` means here and now (JOURNAL_STREAM, isatty(stderr)).
Sink resolve(Sink s);

// Sets the level and sink of every logger made by logger() (before and after this call).
// Idempotent; thread-safe as spdlog is. Without a call: info, automatic.
void setup(const Options& options);

// The process's logger for `name` (e.g. "hexnav-executive"), made on first use; writes to stderr.
std::shared_ptr<spdlog::logger> logger(const std::string& name);

// --log-level LEVEL and --log-sink auto|terminal|journal|plain on a command line; call
// setup(options) after parsing. HEXNAV_LOG_LEVEL in the environment sets the default.
void add_cli_options(CLI::App& app, Options& options);

// The line format of a sink (spdlog pattern; %* is the journal priority prefix) and a formatter
// for it (what setup() installs; tests format through it).
std::string pattern(Sink s);
std::unique_ptr<spdlog::formatter> make_formatter(Sink s);

}  // namespace hexnav::log
