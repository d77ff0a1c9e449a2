#include "hexnav/log/log.hpp"

#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>

#include "hexnav/common/cli11.hpp"

namespace hexnav::log {

namespace {

// The syslog priority journald takes from a "<N>" line prefix (sd-daemon(3)).
class JournalPriority final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    int prio = 6;  // info
    switch (msg.level) {
      case spdlog::level::trace:
      case spdlog::level::debug: prio = 7; break;
      case spdlog::level::info: prio = 6; break;
      case spdlog::level::warn: prio = 4; break;
      case spdlog::level::err: prio = 3; break;
      case spdlog::level::critical: prio = 2; break;
      default: break;
    }
    const char text[3] = {'<', static_cast<char>('0' + prio), '>'};
    dest.append(text, text + 3);
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<JournalPriority>(); }
};

struct State {
  std::mutex mutex;
  Options options;
  bool configured = false;
  spdlog::sink_ptr sink;  // shared by every logger
};

State& state() {
  static State s;
  return s;
}

spdlog::sink_ptr make_sink(Sink s) {
  spdlog::sink_ptr sink;
  if (s == Sink::terminal) {
    sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  } else {
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  }
  sink->set_formatter(make_formatter(s));
  return sink;
}

void configure_locked(State& st) {
  st.sink = make_sink(resolve(st.options.sink));
  spdlog::apply_all([&](const std::shared_ptr<spdlog::logger>& l) {
    l->sinks().assign(1, st.sink);
    l->set_level(st.options.level);
  });
  st.configured = true;
}

std::optional<spdlog::level::level_enum> env_level() {
  const char* e = std::getenv("HEXNAV_LOG_LEVEL");
  return e == nullptr ? std::nullopt : parse_level(e);
}

}  // namespace

std::optional<spdlog::level::level_enum> parse_level(std::string_view n) {
  if (n == "trace") return spdlog::level::trace;
  if (n == "debug") return spdlog::level::debug;
  if (n == "info") return spdlog::level::info;
  if (n == "warning" || n == "warn") return spdlog::level::warn;
  if (n == "error") return spdlog::level::err;
  if (n == "critical") return spdlog::level::critical;
  if (n == "off") return spdlog::level::off;
  return std::nullopt;
}

const char* level_names() { return "trace|debug|info|warning|error|critical|off"; }

Sink resolve(Sink s) {
  if (s != Sink::automatic) return s;
  if (std::getenv("JOURNAL_STREAM") != nullptr) return Sink::journal;
  return ::isatty(STDERR_FILENO) == 1 ? Sink::terminal : Sink::plain;
}

std::string pattern(Sink s) {
  switch (resolve(s)) {
    case Sink::journal: return "%*[%n] %v";
    case Sink::terminal: return "%Y-%m-%d %H:%M:%S.%e [%n] %^%l%$: %v";
    default: return "%Y-%m-%d %H:%M:%S.%e [%n] %l: %v";
  }
}

std::unique_ptr<spdlog::formatter> make_formatter(Sink s) {
  auto f = std::make_unique<spdlog::pattern_formatter>();
  f->add_flag<JournalPriority>('*').set_pattern(pattern(s));
  return f;
}

void setup(const Options& options) {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  st.options = options;
  configure_locked(st);
}

std::shared_ptr<spdlog::logger> logger(const std::string& name) {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  if (auto l = spdlog::get(name)) return l;
  if (!st.configured) {
    if (auto lvl = env_level()) st.options.level = *lvl;
    configure_locked(st);
  }
  auto l = std::make_shared<spdlog::logger>(name, st.sink);
  l->set_level(st.options.level);
  spdlog::register_logger(l);
  return l;
}

void add_cli_options(CLI::App& app, Options& o) {
  if (auto lvl = env_level()) o.level = *lvl;
  app.add_option_function<std::string>(
         "--log-level",
         [&o](const std::string& v) {
           auto lvl = parse_level(v);
           if (!lvl) throw CLI::ValidationError("--log-level", "'" + v + "' is not one of " + level_names());
           o.level = *lvl;
         },
         std::string("least severity logged: ") + level_names() + " (default info, or $HEXNAV_LOG_LEVEL)")
      ->type_name("LEVEL");
  app.add_option_function<std::string>(
         "--log-sink",
         [&o](const std::string& v) {
           if (v == "auto") o.sink = Sink::automatic;
           else if (v == "terminal") o.sink = Sink::terminal;
           else if (v == "journal") o.sink = Sink::journal;
           else if (v == "plain") o.sink = Sink::plain;
           else throw CLI::ValidationError("--log-sink", "'" + v + "' is not one of auto|terminal|journal|plain");
         },
         "where log lines go and how: auto (journal under systemd, terminal on a TTY, else plain), terminal, journal, plain")
      ->type_name("SINK");
}

}  // namespace hexnav::log
