#include "hexnav/log/log.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <regex>
#include <spdlog/sinks/ostream_sink.h>
#include <sstream>

#include "hexnav/common/cli11.hpp"

using namespace hexnav::log;

namespace {
std::string format_with(Sink s, spdlog::level::level_enum lvl, const std::string& text) {
  std::ostringstream os;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_st>(os);
  sink->set_formatter(make_formatter(s));
  spdlog::logger l("hexnav-test", sink);
  l.set_level(spdlog::level::trace);
  l.log(lvl, text);
  return os.str();
}
}  // namespace

TEST_CASE("log levels parse by name and nothing else parses", "[log]") {
  CHECK(parse_level("debug") == spdlog::level::debug);
  CHECK(parse_level("warning") == spdlog::level::warn);
  CHECK(parse_level("warn") == spdlog::level::warn);
  CHECK(parse_level("off") == spdlog::level::off);
  CHECK_FALSE(parse_level("loud").has_value());
  CHECK_FALSE(parse_level("").has_value());
}

TEST_CASE("the journal sink prefixes the syslog priority and leaves time stamps to journald", "[log]") {
  CHECK(format_with(Sink::journal, spdlog::level::warn, "overrun") == "<4>[hexnav-test] overrun\n");
  CHECK(format_with(Sink::journal, spdlog::level::err, "x") == "<3>[hexnav-test] x\n");
  CHECK(format_with(Sink::journal, spdlog::level::info, "x") == "<6>[hexnav-test] x\n");
  CHECK(format_with(Sink::journal, spdlog::level::debug, "x") == "<7>[hexnav-test] x\n");
}

TEST_CASE("the plain sink stamps every line with date, time, name and level", "[log]") {
  const std::string line = format_with(Sink::plain, spdlog::level::warn, "no path");
  CHECK(std::regex_match(line, std::regex(R"(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3} \[hexnav-test\] warning: no path\n)")));
}

TEST_CASE("automatic means the journal under systemd", "[log]") {
  ::setenv("JOURNAL_STREAM", "8:1234", 1);
  CHECK(resolve(Sink::automatic) == Sink::journal);
  ::unsetenv("JOURNAL_STREAM");
  CHECK(resolve(Sink::automatic) != Sink::journal);
  CHECK(resolve(Sink::plain) == Sink::plain);
}

TEST_CASE("the log level and log sink options set the options and refuse unknown names", "[log]") {
  {
    CLI::App app;
    Options o;
    add_cli_options(app, o);
    const char* argv[] = {"x", "--log-level", "debug", "--log-sink", "journal"};
    app.parse(5, argv);
    CHECK(o.level == spdlog::level::debug);
    CHECK(o.sink == Sink::journal);
  }
  CLI::App app;
  Options o;
  add_cli_options(app, o);
  const char* argv[] = {"x", "--log-level", "loud"};
  CHECK_THROWS_WITH(app.parse(3, argv), Catch::Contains("'loud' is not one of"));
}

TEST_CASE("loggers made before and after setup() follow its level", "[log]") {
  auto before = logger("hexnav-test-before");
  setup(Options{spdlog::level::err, Sink::plain});
  auto after = logger("hexnav-test-after");
  CHECK(before->level() == spdlog::level::err);
  CHECK(after->level() == spdlog::level::err);
  CHECK(logger("hexnav-test-after") == after);  // one logger per name
  setup(Options{});
  CHECK(before->level() == spdlog::level::info);
}
