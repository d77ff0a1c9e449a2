// What the executive's loop hands over and formats without allocating: FixedText (fixed_text.hpp),
// the mailbox, the SPSC ring and the sequence lock (lockfree.hpp), across threads. No DDS traffic.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstring>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/fixed_text.hpp"
#include "hexnav/executive/adapter/lockfree.hpp"
#include "hexnav/executive/wire/modes.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::adapter;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("FixedText formats numbers without allocating or overflowing", "[executive][adapter]") {
  FixedText<64> t;
  t.add("a").add_uint(0).add(" ").add_int(-42).add(" ").add_number(1.5).add(" ").add_number(-0.0004).add(" ");
  t.add_number(2.0).add(" ").add_number(kNaN).add(" ").add_number(-kInf).add(" ").add_number(3e20).add(" ").add_number(0.125, 2);
  CHECK(std::string(t.view()) == "a0 -42 1.5 -0 2 nan -inf 1e15+ 0.13");
  t.clear();
  t.add_int(std::numeric_limits<std::int64_t>::min());
  CHECK(std::string(t.view()) == "-9223372036854775808");
  FixedText<8> small;
  small.add("0123456789");
  CHECK(std::string(small.c_str()) == "0123456");
}

TEST_CASE("the mailbox hands items over lock-free and returns them to be freed by the producer", "[executive][adapter][lockfree]") {
  struct Item {
    int value;
    std::atomic<int>* freed;
    ~Item() { freed->fetch_add(1); }
  };
  std::atomic<int> freed{0};
  Mailbox<Item> box;
  CHECK(box.take() == nullptr);
  CHECK_FALSE(box.post(std::unique_ptr<Item>(new Item{1, &freed})));
  // An item not yet taken is replaced, and given back to the producer.
  auto replaced = box.post(std::unique_ptr<Item>(new Item{2, &freed}));
  REQUIRE(replaced);
  CHECK(replaced->value == 1);
  replaced.reset();
  CHECK(freed == 1);
  Item* current = box.take();
  REQUIRE(current);
  CHECK(current->value == 2);
  CHECK(box.take() == nullptr);
  box.post(std::unique_ptr<Item>(new Item{3, &freed}));
  Item* next = box.take();
  REQUIRE(next);
  box.give_back(current);
  // The return slot is full: nothing more is taken until the producer collects.
  box.post(std::unique_ptr<Item>(new Item{4, &freed}));
  CHECK(box.take() == nullptr);
  CHECK(box.collect()->value == 2);
  Item* fourth = box.take();
  REQUIRE(fourth);
  CHECK(fourth->value == 4);
  box.give_back(next);
  delete fourth;
  CHECK(box.collect()->value == 3);
  CHECK(freed == 4);

  // Concurrently: every item posted is either taken or replaced, and freed exactly once.
  std::atomic<int> freed2{0};
  Mailbox<Item> box2;
  std::atomic<bool> done{false};
  int posted = 0;
  std::atomic<bool> in_order{true};  // Catch's assertions are for the test's own thread
  std::thread consumer([&] {
    Item* cur = nullptr;
    int last = 0;
    while (!done.load()) {
      if (Item* fresh = box2.take()) {
        if (fresh->value <= last) in_order = false;  // newer only
        last = fresh->value;
        box2.give_back(cur);
        cur = fresh;
      }
    }
    delete cur;
  });
  for (int i = 1; i <= 20000; ++i) {
    box2.post(std::unique_ptr<Item>(new Item{i, &freed2}));
    ++posted;
    box2.collect();
  }
  done = true;
  consumer.join();
  box2.collect();
  while (Item* left = box2.take()) delete left;
  CHECK(freed2 == posted);
  CHECK(in_order);
}

TEST_CASE("the SPSC ring and the sequence lock hand over consistent values across threads", "[executive][adapter][lockfree]") {
  SpscRing<std::uint64_t, 8> ring;
  for (std::uint64_t i = 0; i < 8; ++i) CHECK(ring.push(i));
  CHECK_FALSE(ring.push(99));  // full: the producer counts a drop
  std::uint64_t v = 0;
  CHECK(ring.pop(v));
  CHECK(v == 0);

  SpscRing<std::uint64_t, 64> r2;
  std::thread prod([&] {
    for (std::uint64_t i = 1; i <= 100000;) {
      if (r2.push(i)) ++i;
    }
  });
  std::uint64_t expect = 1;
  while (expect <= 100000) {
    if (r2.pop(v)) {
      REQUIRE(v == expect);
      ++expect;
    }
  }
  prod.join();

  struct Pair {
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    char text[40] = {};
  };
  SeqLock<Pair> lock;
  Pair first;
  first.b = ~first.a;
  lock.store(first);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    Pair p;
    for (std::uint64_t i = 1; !stop.load(); ++i) {
      p.a = i;
      p.b = ~i;
      p.text[0] = static_cast<char>('a' + i % 26);
      p.text[39] = p.text[0];
      lock.store(p);
    }
  });
  std::uint64_t last = 0;
  for (int i = 0; i < 200000; ++i) {
    const Pair p = lock.load();
    REQUIRE(p.b == ~p.a);  // never torn
    REQUIRE(p.text[0] == p.text[39]);
    REQUIRE(p.a >= last);
    last = p.a;
  }
  stop = true;
  writer.join();
}
