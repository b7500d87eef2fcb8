// WorkerPool: every task runs exactly once per run(), run() returns only after all have
// returned, the pool is reused across many runs, and run() allocates nothing.
#include <catch2/catch.hpp>

#include <array>
#include <atomic>

#include "alloc_counter.hpp"
#include "footing/platform/worker_pool.hpp"

using footing::TaskRef;
using footing::platform::WorkerPool;
using footing::test::AllocationCounter;

TEST_CASE("a pool of one runs the tasks in order on the caller's thread", "[pool]") {
  WorkerPool pool(1);
  CHECK(pool.concurrency() == 1);
  std::array<int, 5> order{};
  int next = 0;
  auto task = [&](int i) noexcept { order[static_cast<std::size_t>(i)] = next++; };
  pool.run(5, task);
  CHECK(order == std::array<int, 5>{0, 1, 2, 3, 4});
}

TEST_CASE("every task runs exactly once per run, and run returns after the last", "[pool]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  for (int threads : {2, 3}) {
    WorkerPool pool(threads);
    CHECK(pool.concurrency() == threads);
    std::array<std::atomic<int>, 16> ran{};
    for (int round = 0; round < 2000; ++round) {
      const int count = 1 + round % 16;
      auto task = [&](int i) noexcept {
        // Some work, so that the other threads take part.
        volatile int spin = 0;
        for (int k = 0; k < 50 * (i + 1); ++k) spin = spin + k;
        ran[static_cast<std::size_t>(i)].fetch_add(1, std::memory_order_relaxed);
      };
      pool.run(count, task);
      // Every task has returned: their increments are all visible now.
      for (int i = 0; i < 16; ++i) {
        const int expected = i < count ? 1 : 0;
        REQUIRE(ran[static_cast<std::size_t>(i)].exchange(0) == expected);
      }
    }
  }
}

TEST_CASE("run allocates nothing after construction", "[pool][alloc]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  WorkerPool pool(2);
  std::atomic<int> sum{0};
  auto task = [&](int i) noexcept { sum.fetch_add(i); };
  pool.run(4, task);  // warm
  AllocationCounter counter;
  for (int r = 0; r < 100; ++r) pool.run(4, task);
  CHECK(counter.allocations() == 0);
  CHECK(sum.load() == 101 * 6);
}
