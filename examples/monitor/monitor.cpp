// hexnav-monitor: a read-only ground-station view of one vehicle, as a component outside hexnav
// would write it against the installed package (find_package(hexnav), hexnav::dds). It reads
// ExecutiveStatus (mode, clearance) and VehicleState (position) and prints one line per status:
//
//   hexnav-monitor [--domain N] [--vehicle-id N] [--count N] [--timeout S]
//
// It only reads: no writer, and VehicleState is read best-effort so that the vehicle's reliable
// writer never waits on it. Exits 0 when the vehicle's mission ends (ARRIVED or ABORTED) or after
// --count lines, 1 when no status arrives within --timeout wall seconds, 2 on bad arguments;
// SIGINT/SIGTERM end it (0).
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

struct Options {
  long domain = 0;
  long vehicle = 1;
  long count = 0;      // 0: until the mission ends
  double timeout_s = 30;
};

bool parse_long(const char* s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf(
          "usage: hexnav-monitor [--domain N] [--vehicle-id N] [--count N] [--timeout S]\n"
          "Prints the mode, position and clearance of one hexnav vehicle from its DDS topics (read only).\n"
          "  --domain N      DDS domain of the flight system (default 0)\n"
          "  --vehicle-id N  the vehicle (default 1)\n"
          "  --count N       stop after N lines (default: when the mission ends)\n"
          "  --timeout S     give up when no status arrives for S wall seconds (default 30)\n");
      std::exit(0);
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "hexnav-monitor: %s needs a value (see --help)\n", a.c_str());
      return std::nullopt;
    }
    const char* v = argv[++i];
    long n = 0;
    if (a == "--domain" && parse_long(v, 0, 230, n)) {
      o.domain = n;
    } else if (a == "--vehicle-id" && parse_long(v, 0, 0xffffffffL, n)) {
      o.vehicle = n;
    } else if (a == "--count" && parse_long(v, 1, 1000000000L, n)) {
      o.count = n;
    } else if (a == "--timeout" && parse_long(v, 1, 86400, n)) {
      o.timeout_s = static_cast<double>(n);
    } else {
      std::fprintf(stderr, "hexnav-monitor: bad argument %s %s (see --help)\n", a.c_str(), v);
      return std::nullopt;
    }
  }
  return o;
}

// ExecMode as an integer (UBSan rejects loading an out-of-range enum off the wire).
const char* mode_name(std::int64_t m) {
  switch (m) {
    case hexnav_msg_MODE_IDLE: return "idle";
    case hexnav_msg_MODE_FOLLOWING: return "following";
    case hexnav_msg_MODE_AVOIDING: return "avoiding";
    case hexnav_msg_MODE_HOLDING: return "holding";
    case hexnav_msg_MODE_ARRIVED: return "arrived";
    case hexnav_msg_MODE_ABORTED: return "aborted";
    default: return "unknown";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const auto parsed = parse(argc, argv);
  if (!parsed) return 2;
  const Options o = *parsed;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  using namespace hexnav::dds;
  try {
    // CYCLONEDDS_URI when set; hexnav's loopback config otherwise (never Cyclone's multicast default).
    const auto domain = open_domain(static_cast<dds_domainid_t>(o.domain));
    Participant p(static_cast<dds_domainid_t>(o.domain));
    // The topics with hexnav's QoS, so they match its writers (a reader may ask for less).
    Topic<hexnav_msg_ExecutiveStatus> status_topic(p, profile::executive_status());
    Topic<hexnav_msg_VehicleState> state_topic(p, profile::vehicle_state());
    Reader<hexnav_msg_ExecutiveStatus> status(p, status_topic, profile::executive_status());
    // In every partition, the default one included: a lockstep fleet's states are each in their
    // vehicle's (dds::fleet_state_partition).
    Reader<hexnav_msg_VehicleState> state(p, state_topic, Qos().best_effort().volatile_durability().keep_last(1), "*");
    WaitSet ws(p);
    ws.attach(status.data_condition(), 1);
    ws.attach(state.data_condition(), 2);
    std::fprintf(stderr, "hexnav-monitor: vehicle %ld on DDS domain %ld (%s)\n", o.vehicle, o.domain,
                 config_description().c_str());

    bool have_state = false;
    double x = 0, y = 0, t = 0;
    long lines = 0;
    using Clock = std::chrono::steady_clock;
    auto last_status = Clock::now();
    while (g_stop == 0) {
      const dds_return_t n = ws.wait(DDS_MSECS(200));
      if (n < 0) {
        std::fprintf(stderr, "hexnav-monitor: waitset: %s\n", dds_strretcode(n));
        return 1;
      }
      state.take_each([&](const hexnav_msg_VehicleState& s, const dds_sample_info_t& info) {
        if (!info.valid_data || s.vehicle_id != o.vehicle) return;
        x = s.x_m;
        y = s.y_m;
        t = static_cast<double>(s.stamp_ns) * 1e-9;
        have_state = true;
      });
      bool ended = false;
      bool got = false;
      status.take_each([&](const hexnav_msg_ExecutiveStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data || s.vehicle_id != o.vehicle) return;
        got = true;
        const auto mode = static_cast<std::int64_t>(s.mode);
        if (have_state) {
          std::printf("t %8.1f s  mode %-9s  position (%7.1f, %7.1f) m  clearance %6.1f m\n", t, mode_name(mode), x, y,
                      s.clearance_m);
        } else {
          std::printf("t        - s  mode %-9s  position        (no state yet)  clearance %6.1f m\n", mode_name(mode),
                      s.clearance_m);
        }
        std::fflush(stdout);
        ++lines;
        // A status of a mission (mission_id set) that is over; a restarted monitor reads the
        // durable last status of the previous mission too, and stops on it as well.
        if (s.mission_id != 0 && (mode == hexnav_msg_MODE_ARRIVED || mode == hexnav_msg_MODE_ABORTED)) ended = true;
      });
      if (ended || (o.count > 0 && lines >= o.count)) return 0;
      if (got) last_status = Clock::now();
      if (Clock::now() - last_status >= std::chrono::duration<double>(o.timeout_s)) {
        std::fprintf(stderr, "hexnav-monitor: no ExecutiveStatus of vehicle %ld on domain %ld within %.0f s\n", o.vehicle,
                     o.domain, o.timeout_s);
        return 1;
      }
    }
    return 0;
  } catch (const DdsError& e) {
    std::fprintf(stderr, "hexnav-monitor: DDS: %s\n", e.what());
    return 1;
  }
}
