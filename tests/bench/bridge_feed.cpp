// hexnav_bench_bridge_feed VEHICLES HZ SECONDS DOMAIN: the bridge benchmark's source
// (docs/bridge.md#benchmarks). Writes VehicleState for VEHICLES vehicles at HZ on absolute
// deadlines for SECONDS, each sample's stamp_ns the CLOCK_REALTIME time of its write, so a client
// of hexnav-bridge computes DDS sample -> WebSocket frame latency from the FrameTransform's
// timestamp. The vehicles fly circles. Prints how many it wrote. Secured with $HEXNAV_SECURITY_DIR
// when set (tests/web's secured test runs it as the observer, whose writer must be refused: exit 1).
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/security.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: hexnav_bench_bridge_feed VEHICLES HZ SECONDS DOMAIN\n");
    return 2;
  }
  const int n = std::atoi(argv[1]);
  const double hz = std::atof(argv[2]), secs = std::atof(argv[3]);
  const int domain = std::atoi(argv[4]);
  if (n < 1 || n > 64 || !(hz > 0 && hz <= 1000) || !(secs > 0) || domain < 0 || domain > 230) {
    std::fprintf(stderr, "hexnav_bench_bridge_feed: bad arguments\n");
    return 2;
  }
  using namespace hexnav::dds;
  const hexnav::Result<std::string> secured = setup_security("", /*plain_flag=*/false);
  if (!secured) {
    std::fprintf(stderr, "hexnav_bench_bridge_feed: %s\n", secured.error().to_string().c_str());
    return 2;
  }
  const std::string& banner = *secured;
  const auto dom = open_domain(domain);
  std::optional<Participant> p;
  std::optional<Topic<hexnav_msg_VehicleState>> topic;
  std::optional<Writer<hexnav_msg_VehicleState>> writer;
  try {
    p.emplace(domain);
    topic.emplace(*p, profile::vehicle_state());
    writer.emplace(*p, *topic, profile::vehicle_state());
  } catch (const DdsError& e) {
    std::fprintf(stderr, "hexnav_bench_bridge_feed: cannot write VehicleState (%s): %s\n", banner.c_str(), e.what());
    return 1;
  }
  auto& w = *writer;
  w.wait_for_readers(1, DDS_SECS(10));
  const long period_ns = static_cast<long>(1e9 / hz);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const long ticks = static_cast<long>(secs * hz);
  long written = 0;
  for (long k = 0; k < ticks; ++k) {
    for (int v = 1; v <= n; ++v) {
      timespec now{};
      clock_gettime(CLOCK_REALTIME, &now);
      hexnav_msg_VehicleState s{};
      s.vehicle_id = static_cast<std::uint32_t>(v);
      s.stamp_ns = static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
      s.seq = static_cast<std::uint64_t>(k + 1);
      const double a = 0.01 * static_cast<double>(k) + v;
      s.x_m = 1000 * v + 500 * std::cos(a);
      s.y_m = 1000 + 500 * std::sin(a);
      s.heading_rad = std::remainder(a + M_PI / 2, 2 * M_PI);
      s.v_mps = 50;
      if (w.write(s) == DDS_RETCODE_OK) ++written;
    }
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000) {
      next.tv_nsec -= 1000000000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  std::printf("bridge_feed: %ld states written (%d vehicles, %.0f Hz, %.0f s)\n", written, n, hz, secs);
  return 0;
}
