#include "hexnav/bridge/hub.hpp"

#include <catch2/catch.hpp>

#include <thread>

using namespace hexnav;
using namespace hexnav::bridge;

namespace {
std::vector<ChannelInfo> two_channels() {
  return {{1, "/a", "json", "x", "{}", "jsonschema"}, {2, "/b", "json", "y", "{}", "jsonschema"}};
}
std::string payload_of(const std::string& frame) { return frame.substr(13); }
}  // namespace

TEST_CASE("a late subscriber gets the latched messages, a withdrawn key is forgotten, unlatched ones are not kept", "[bridge]") {
  Hub hub(two_channels());
  const std::string k1 = "1", k2 = "2";
  hub.publish(1, 10, "map-old", &k1);
  hub.publish(1, 11, "map", &k1);  // replaces
  hub.publish(1, 12, "other", &k2);
  hub.publish(1, 13, "stream");    // not latched
  hub.unlatch(1, k2);
  auto c = hub.connect(16, nullptr);
  REQUIRE(hub.subscribe(c, 7, 1).ok());
  const auto got = c->take();
  REQUIRE(got.size() == 1);
  CHECK(payload_of(*got[0]) == "map");
  CHECK(error_text(hub.subscribe(c, 7, 2)) == "subscribe: subscription id 7 is in use");
  CHECK(error_text(hub.subscribe(c, 8, 9)) == "subscribe: no channel 9");
  CHECK(hub.subscribe(c, 8, 9).error().kind == ErrorKind::not_found);
}

TEST_CASE("a client's queue is bounded: its oldest frames are dropped and counted, other clients get all", "[bridge]") {
  Hub hub(two_channels());
  int notified = 0;
  auto slow = hub.connect(4, [&] { ++notified; });
  auto fast = hub.connect(1000, nullptr);
  REQUIRE(hub.subscribe(slow, 1, 2).ok());
  REQUIRE(hub.subscribe(fast, 1, 2).ok());
  for (int i = 0; i < 10; ++i) hub.publish(2, static_cast<std::uint64_t>(i), std::to_string(i));
  CHECK(notified == 1);  // once until it takes
  const auto s = slow->take();
  REQUIRE(s.size() == 4);
  CHECK(payload_of(*s.front()) == "6");
  CHECK(payload_of(*s.back()) == "9");
  CHECK(slow->dropped() == 6);
  CHECK(fast->take().size() == 10);
  CHECK(hub.dropped_total() == 6);
  hub.disconnect(slow);
  CHECK(hub.dropped_total() == 6);  // kept after it left
  CHECK(hub.clients() == 1);
}

TEST_CASE("publishing from one thread while another subscribes and takes loses nothing a big queue holds", "[bridge]") {
  Hub hub(two_channels());
  auto c = hub.connect(100000, nullptr);
  REQUIRE(hub.subscribe(c, 1, 1).ok());
  std::thread pub([&] {
    for (int i = 0; i < 5000; ++i) hub.publish(1, static_cast<std::uint64_t>(i), "x");
  });
  std::size_t got = 0;
  while (got < 5000) got += c->take().size();
  pub.join();
  CHECK(got == 5000);
  CHECK(c->dropped() == 0);
}
