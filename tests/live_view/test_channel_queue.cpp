#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/live_view/channel_queue.hpp"

using footing::Nanoseconds;
using footing::live_view::ChannelQueue;

namespace {

std::span<const std::byte> bytes_of(const std::string& s) {
  return std::as_bytes(std::span<const char>(s.data(), s.size()));
}

std::vector<std::string> drain_all(ChannelQueue& q, std::vector<Nanoseconds>* stamps = nullptr) {
  std::vector<std::string> out;
  q.drain([&](Nanoseconds t, std::span<const std::byte> b) {
    out.emplace_back(reinterpret_cast<const char*>(b.data()), b.size());
    if (stamps) stamps->push_back(t);
  });
  return out;
}

}  // namespace

TEST_CASE("a channel queue hands messages over in order with their stamps") {
  ChannelQueue q(4, 16);
  REQUIRE(q.publish(10, bytes_of("a")));
  REQUIRE(q.publish(20, bytes_of("bb")));
  REQUIRE(q.publish(30, bytes_of("")));
  CHECK(q.size() == 3);
  std::vector<Nanoseconds> stamps;
  CHECK(drain_all(q, &stamps) == std::vector<std::string>{"a", "bb", ""});
  CHECK(stamps == std::vector<Nanoseconds>{10, 20, 30});
  CHECK(q.size() == 0);
  CHECK(q.counters().published == 3);
  CHECK(q.counters().dropped() == 0);
}

TEST_CASE("a full channel queue refuses the newest message and counts it") {
  ChannelQueue q(2, 8);
  CHECK(q.publish(1, bytes_of("one")));
  CHECK(q.publish(2, bytes_of("two")));
  CHECK_FALSE(q.publish(3, bytes_of("three")));
  CHECK(q.counters().dropped_full == 1);
  CHECK(drain_all(q) == std::vector<std::string>{"one", "two"});
  // Room again after the drain; the slots wrap around.
  for (int round = 0; round < 5; ++round) {
    CHECK(q.publish(4, bytes_of("x")));
    CHECK(q.publish(5, bytes_of("y")));
    CHECK(drain_all(q) == std::vector<std::string>{"x", "y"});
  }
  CHECK(q.counters().published == 12);
}

TEST_CASE("a message larger than the slot is refused and counted, not cut") {
  ChannelQueue q(2, 4);
  CHECK(q.publish(1, bytes_of("four")));
  CHECK_FALSE(q.publish(2, bytes_of("fives")));
  CHECK(q.counters().dropped_oversized == 1);
  CHECK(drain_all(q) == std::vector<std::string>{"four"});
}

TEST_CASE("publishing allocates nothing") {
  ChannelQueue q(4, 64);
  const std::string msg(64, 'm');
  footing::test::AllocationCounter scope;
  for (int i = 0; i < 10; ++i) (void)q.publish(i, bytes_of(msg));
  CHECK(scope.allocations() == 0);
  CHECK(q.counters().published == 4);
  CHECK(q.counters().dropped_full == 6);
}
