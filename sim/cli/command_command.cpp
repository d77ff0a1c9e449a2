// `hexnav command`: a ground station's one command to a vehicle's executive over DDS
// (hexnav/flight_command), then its acknowledgement in hexnav/executive_status
// (docs/cli.md#hexnav-command, docs/executive.md#ground-station-commands).
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/security.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

namespace dds = hexnav::dds;
using Clock = std::chrono::steady_clock;

// Exit statuses of `hexnav command` (docs/cli.md): accepted 0, rejected 1, bad input 2, no answer 4.
constexpr int kExitRejected = 1;
constexpr int kExitNoAnswer = 4;

struct CommandOptions {
  std::string kind;
  std::vector<double> goal;  // x y, m, map frame (new-goal)
  std::uint32_t vehicle_id = 1;
  int domain = 0;
  std::uint64_t seq = 0;  // 0: microseconds of the wall clock (increasing across invocations)
  double timeout_s = 5.0;
  std::string security;  // the ground-station role's credentials (docs/security.md); empty: $HEXNAV_SECURITY_DIR or plain
};

hexnav_msg_FlightCommandKind kind_of(const std::string& k) {
  if (k == "abort") return hexnav_msg_FLIGHT_COMMAND_ABORT;
  if (k == "hold") return hexnav_msg_FLIGHT_COMMAND_HOLD;
  if (k == "resume") return hexnav_msg_FLIGHT_COMMAND_RESUME;
  return hexnav_msg_FLIGHT_COMMAND_NEW_GOAL;
}

Result<int> run_command(const CommandOptions& o) {
  if (o.kind == "new-goal" && o.goal.size() != 2) return Error{"", "new-goal needs --goal X Y (m, map frame)"};
  if (o.kind != "new-goal" && !o.goal.empty()) return Error{"", "--goal is for new-goal only"};
  const std::uint64_t seq =
      o.seq != 0 ? o.seq
                 : static_cast<std::uint64_t>(
                       std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  // A tool, not a service: without credentials it sends plain (a secured executive does not hear
  // it), as it always did; with them it must be a role that may command.
  const bool plain = dds::security_dir(o.security).empty();
  if (const Result<std::string> secured = dds::setup_security(o.security, plain, {"ground-station", "sim-*"}); !secured) {
    std::fprintf(stderr, "hexnav command: %s\n", secured.error().to_string().c_str());
    return kExitBadInput;
  }
  const auto domain_id = static_cast<dds_domainid_t>(o.domain);
  const std::optional<dds::Domain> domain = dds::open_domain(domain_id);
  dds::Participant p(domain_id);
  dds::Topic<hexnav_msg_FlightCommand> ct(p, dds::profile::flight_command());
  dds::Writer<hexnav_msg_FlightCommand> writer(p, ct, dds::profile::flight_command());
  dds::Topic<hexnav_msg_ExecutiveStatus> st(p, dds::profile::executive_status());
  // Secured, executive_status is per vehicle (docs/security.md#vehicles-are-separated): read in the
  // vehicle's partition, and an answer is taken only from a writer in it (another executive's
  // key cannot answer for this vehicle).
  dds::WriterPartitions status_writers;
  dds::Reader<hexnav_msg_ExecutiveStatus> status(p, st, dds::profile::executive_status(), dds::vehicle_partition(o.vehicle_id),
                                                 status_writers);
  unsigned long long forged = 0;
  dds::WaitSet ws(p);
  ws.attach(status.data_condition(), 1);

  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  const auto left_ns = [&] { return std::max<std::int64_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(end - Clock::now()).count()); };
  // The topic is volatile: a command written before the executive's reader matched is lost.
  if (!writer.wait_for_readers(1, left_ns())) {
    std::fprintf(stderr, "hexnav command: no executive reads hexnav/flight_command on DDS domain %d within %.1f s\n", o.domain,
                 o.timeout_s);
    return kExitNoAnswer;
  }
  // The answers already given (the status is durable: an old answer to the same seq must not
  // count): the latest status of this vehicle before the command, if the executive has one.
  std::uint64_t answered_before = 0;
  bool have_status = false;
  const auto take_status = [&](auto&& on) {
    status.take_each([&](const hexnav_msg_ExecutiveStatus& s, const dds_sample_info_t& info) {
      if (!info.valid_data || s.vehicle_id != o.vehicle_id) return;
      if (p.secured() && !status_writers.writer_in(info, dds::WriterPartitions::Prefix::vehicle, s.vehicle_id)) {
        if (forged++ == 0)
          std::fprintf(stderr, "hexnav command: an executive_status of vehicle %u from a writer not in partition v%u ignored "
                       "(its permissions do not let it speak for vehicle %u)\n", o.vehicle_id, o.vehicle_id, o.vehicle_id);
        return;
      }
      on(s);
    });
  };
  const auto baseline_end = Clock::now() + std::chrono::seconds(1);
  while (!have_status && Clock::now() < std::min(end, baseline_end)) {
    take_status([&](const hexnav_msg_ExecutiveStatus& s) {
      have_status = true;
      answered_before = s.commands_accepted + s.commands_rejected;
    });
    if (!have_status) ws.wait(DDS_MSECS(50));
  }
  hexnav_msg_FlightCommand c{};
  c.vehicle_id = o.vehicle_id;
  c.seq = seq;
  c.kind = kind_of(o.kind);
  if (o.goal.size() == 2) c.goal_m = {o.goal[0], o.goal[1]};
  c.issued_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  if (writer.write(c) != DDS_RETCODE_OK) {
    std::fprintf(stderr, "hexnav command: writing the command failed\n");
    return 3;
  }
  for (;;) {
    std::optional<std::pair<bool, std::string>> answer;
    take_status([&](const hexnav_msg_ExecutiveStatus& s) {
      if (s.command_seq == seq && s.commands_accepted + s.commands_rejected > answered_before) answer = {s.command_accepted, s.command_reason};
    });
    if (answer) {
      if (answer->first) {
        std::printf("vehicle %u: %s (seq %llu) accepted\n", o.vehicle_id, o.kind.c_str(), static_cast<unsigned long long>(seq));
        return kExitOk;
      }
      std::printf("vehicle %u: %s (seq %llu) rejected: %s\n", o.vehicle_id, o.kind.c_str(), static_cast<unsigned long long>(seq),
                  answer->second.c_str());
      return kExitRejected;
    }
    const std::int64_t left = left_ns();
    if (left <= 0) break;
    ws.wait(std::min<std::int64_t>(left, DDS_MSECS(100)));
  }
  std::fprintf(stderr, "hexnav command: no acknowledgement of seq %llu from vehicle %u's executive within %.1f s\n",
               static_cast<unsigned long long>(seq), o.vehicle_id, o.timeout_s);
  return kExitNoAnswer;
}

}  // namespace

Command add_command_command(CLI::App& app) {
  auto o = std::make_shared<CommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "command", "Send one ground-station command (abort, hold, resume, new-goal) to a vehicle's executive and wait for its answer");
  sub->add_option("KIND", o->kind, "abort | hold | resume | new-goal")
      ->required()
      ->check(CLI::IsMember({"abort", "hold", "resume", "new-goal"}));
  sub->add_option("--goal", o->goal, "new-goal: the goal X Y (m, map frame)")->expected(2);
  sub->add_option("--vehicle", o->vehicle_id, "The vehicle's id")->capture_default_str();
  sub->add_option("--domain", o->domain, "DDS domain id")->check(CLI::Range(0, 230))->capture_default_str();
  sub->add_option("--seq", o->seq, "Sequence number (default: microseconds of the wall clock)");
  sub->add_option("--security", o->security,
                  "DDS Security: the ground-station role's credentials directory (default $HEXNAV_SECURITY_DIR; neither: plain)");
  sub->add_option("--timeout", o->timeout_s, "Wall seconds to wait for the executive and its answer")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  return {sub, [o] { return run_command(*o); }};
}

}  // namespace hexnav::cli
