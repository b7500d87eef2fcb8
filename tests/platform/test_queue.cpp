// SPSC queue and slot pool: capacity, refuse-newest overruns, latest-only consumption,
// no allocation after construction, and ordering across two real threads.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/platform/queue.hpp"

using footing::platform::SpscPool;
using footing::platform::SpscQueue;
using footing::test::AllocationCounter;

TEST_CASE("the allocation counter sees operator new on this thread", "[alloc]") {
  AllocationCounter counter;
  auto* p = new int(3);
  std::vector<int> v(100);
  CHECK(counter.allocations() == 2);
  CHECK(counter.bytes() >= sizeof(int) + 100 * sizeof(int));
  delete p;
  std::vector<int>().swap(v);
  CHECK(counter.deallocations() == 2);
  counter.mark();
  CHECK(counter.allocations() == 0);
}

TEST_CASE("the allocation counter ignores other threads", "[alloc]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  AllocationCounter counter;
  std::atomic<bool> go{false};
  std::atomic<std::size_t> other_thread_bytes{0};
  std::thread t([&] {
    while (!go.load(std::memory_order_acquire)) {
    }
    std::vector<int> v(1000);
    other_thread_bytes.store(v.capacity() * sizeof(int));
  });  // std::thread allocates its state here, on this thread
  counter.mark();
  go.store(true, std::memory_order_release);
  t.join();
  CHECK(other_thread_bytes.load() == 4000);
  CHECK(counter.allocations() == 0);
}

TEST_CASE("SpscQueue refuses the newest item when full and counts it", "[queue]") {
  SpscQueue<int> q(3);
  CHECK(q.capacity() == 3);
  AllocationCounter counter;
  CHECK(q.push(1));
  CHECK(q.push(2));
  CHECK(q.push(3));
  CHECK_FALSE(q.push(4));
  CHECK(q.overruns() == 1);
  CHECK(q.size() == 3);
  int v = 0;
  REQUIRE(q.pop(v));
  CHECK(v == 1);  // the oldest items were kept
  CHECK(q.push(5));
  REQUIRE(q.pop_latest(v));
  CHECK(v == 5);
  CHECK(q.discarded() == 2);  // 2 and 3
  CHECK_FALSE(q.pop(v));      // empty is not an error
  CHECK(counter.allocations() == 0);
}

struct Scan {
  std::vector<float> ranges_m;
  std::uint64_t seq = 0;
};

TEST_CASE("SpscPool hands slots without copying or allocating", "[queue]") {
  SpscPool<Scan> pool(4, [](std::size_t) {
    Scan s;
    s.ranges_m.resize(footing::kUtm30lxStepCount);
    return s;
  });
  AllocationCounter counter;
  const float* first_buffer = pool.producer_slot().ranges_m.data();
  for (std::uint64_t i = 1; i <= 3; ++i) {
    pool.producer_slot().seq = i;
    REQUIRE(pool.publish());
  }
  // 3 queued, producer holds the 4th: a fourth publish is refused, the slot is kept.
  pool.producer_slot().seq = 4;
  CHECK_FALSE(pool.publish());
  CHECK(pool.overruns() == 1);
  CHECK(pool.producer_slot().seq == 4);

  Scan* s = pool.consume();
  REQUIRE(s != nullptr);
  CHECK(s->seq == 1);
  CHECK(s->ranges_m.data() == first_buffer);  // the very buffer the producer filled
  // Still no free slot (the consumer holds slot 1): refused again.
  CHECK_FALSE(pool.publish());
  s = pool.consume_latest();  // releases seq 1, drops seq 2, returns seq 3
  REQUIRE(s != nullptr);
  CHECK(s->seq == 3);
  CHECK(pool.discarded() == 1);
  REQUIRE(pool.publish());  // seq 4 goes now
  s = pool.consume();
  REQUIRE(s != nullptr);
  CHECK(s->seq == 4);
  CHECK(pool.consume() == nullptr);
  CHECK(pool.published() == 4);
  CHECK(counter.allocations() == 0);
}

TEST_CASE("SpscPool across two threads: in order, each item seen at most once", "[queue]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  constexpr std::uint64_t kItems = 20000;
  SpscPool<Scan> pool(8);
  std::atomic<bool> producer_done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kItems; ++i) {
      pool.producer_slot().seq = i;
      (void)pool.publish();  // refused items are counted as overruns
    }
    producer_done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, received = 0;
  bool ordered = true;
  for (;;) {
    const bool done = producer_done.load(std::memory_order_acquire);
    bool any = false;
    while (Scan* s = pool.consume()) {
      ordered = ordered && s->seq > last;
      last = s->seq;
      ++received;
      any = true;
    }
    if (done) break;
    if (!any) std::this_thread::yield();  // let the producer run on a loaded machine
  }
  producer.join();
  while (Scan* s = pool.consume()) {
    ordered = ordered && s->seq > last;
    last = s->seq;
    ++received;
  }
  CHECK(ordered);
  CHECK(received == pool.published());
  CHECK(pool.published() + pool.overruns() == kItems);
}
