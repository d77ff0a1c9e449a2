// The loop -> publisher hand-off (outbox.hpp): what is posted is written once, the newest wins,
// a replan request's pop-ups travel with it, failures are counted, and a publisher thread wakes
// for posts. No domain: the writes are the test's functions.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cstring>
#include <future>
#include <thread>
#include <vector>

#include "hexnav/executive/adapter/outbox.hpp"

using namespace hexnav::executive::adapter;
using namespace std::chrono_literals;

namespace {

struct Written {
  std::vector<hexnav_msg_ExecutiveStatus> statuses;
  std::vector<hexnav_msg_ReplanRequest> replans;
  std::vector<std::vector<hexnav_msg_Disk>> avoid;
  bool fail = false;
  int publish(Outbox& o) {
    return o.publish(
        [&](const hexnav_msg_ExecutiveStatus& s) {
          statuses.push_back(s);
          return !fail;
        },
        [&](const hexnav_msg_ReplanRequest& r) {
          replans.push_back(r);
          avoid.emplace_back(r.avoid._buffer, r.avoid._buffer + r.avoid._length);
          return !fail;
        });
  }
};

}  // namespace

TEST_CASE("outbox: a posted status is written once, and only the newest of several", "[executive][outbox]") {
  Outbox o;
  Written w;
  CHECK(w.publish(o) == 0);
  o.status().mission_id = 7;
  std::strcpy(o.status().last_error, "first");
  o.post_status();
  CHECK(o.statuses_posted() == 1);
  CHECK(w.publish(o) == 1);
  REQUIRE(w.statuses.size() == 1);
  CHECK(w.statuses[0].mission_id == 7);
  CHECK(std::string(w.statuses[0].last_error) == "first");
  CHECK(w.publish(o) == 0);  // nothing new
  o.status().mission_id = 8;
  o.post_status();
  o.status().mission_id = 9;
  o.post_status();
  CHECK(w.publish(o) == 1);
  CHECK(w.statuses.back().mission_id == 9);
  CHECK(o.write_errors() == 0);
}

TEST_CASE("outbox: a replan request carries its pop-ups in the publisher's own copy", "[executive][outbox]") {
  Outbox o;
  Written w;
  hexnav_msg_ReplanRequest& r = o.replan();
  REQUIRE(r.avoid._maximum == static_cast<std::uint32_t>(kMaxThreats));
  REQUIRE(r.avoid._buffer != nullptr);
  const hexnav_msg_Disk* loop_buffer = r.avoid._buffer;
  r.request_id = 3;
  r.avoid._length = 2;
  r.avoid._buffer[0] = {1, 11, {1.0, 2.0}, 300.0};
  r.avoid._buffer[1] = {1, 12, {3.0, 4.0}, 400.0};
  o.post_replan();
  o.status().mission_id = 1;
  o.post_status();
  CHECK(w.publish(o) == 2);
  REQUIRE(w.replans.size() == 1);
  CHECK(w.replans[0].request_id == 3);
  CHECK(w.replans[0].avoid._buffer != loop_buffer);
  CHECK_FALSE(w.replans[0].avoid._release);
  REQUIRE(w.avoid[0].size() == 2);
  CHECK(w.avoid[0][1].threat_id == 12);
  CHECK(w.avoid[0][1].radius_m == 400.0);
  CHECK(w.publish(o) == 0);
  CHECK(o.replans_posted() == 1);
}

TEST_CASE("outbox: failed writes are counted", "[executive][outbox]") {
  Outbox o;
  Written w;
  w.fail = true;
  o.post_status();
  o.replan();
  o.post_replan();
  CHECK(w.publish(o) == 2);
  CHECK(o.write_errors() == 2);
}

TEST_CASE("outbox: a publisher thread wakes for each post and for wake(), and sees the posts in order", "[executive][outbox]") {
  Outbox o;
  std::atomic<bool> stop{false};
  std::vector<std::uint64_t> seen;  // the publisher's, read after join
  std::thread publisher([&] {
    std::uint32_t mark = o.mark();
    while (!stop.load()) {
      mark = o.wait(mark);
      o.publish(
          [&](const hexnav_msg_ExecutiveStatus& s) {
            seen.push_back(s.mission_id);
            return true;
          },
          [](const hexnav_msg_ReplanRequest&) { return true; });
    }
  });
  constexpr std::uint64_t kPosts = 20000;
  for (std::uint64_t i = 1; i <= kPosts; ++i) {
    o.status().mission_id = i;
    o.post_status();
  }
  stop.store(true);
  o.wake();
  auto joined = std::async(std::launch::async, [&] { publisher.join(); });
  REQUIRE(joined.wait_for(10s) == std::future_status::ready);
  // What the thread missed at the end is still there for a last publish (as join() does).
  Written w;
  w.publish(o);
  if (!w.statuses.empty()) seen.push_back(w.statuses[0].mission_id);
  REQUIRE_FALSE(seen.empty());
  CHECK(seen.back() == kPosts);
  for (std::size_t i = 1; i < seen.size(); ++i) REQUIRE(seen[i] > seen[i - 1]);  // never an old or torn one
}
