#include <catch2/catch.hpp>

#include "footing/core/clock.hpp"

using footing::SimClock;

TEST_CASE("simulated clock moves only when told and never backwards") {
  SimClock clock(100);
  CHECK(clock.now_ns() == 100);
  clock.advance_ns(50);
  CHECK(clock.now_ns() == 150);
  clock.advance_ns(-10);  // ignored: monotonic
  CHECK(clock.now_ns() == 150);
  clock.set_ns(120);      // ignored: in the past
  CHECK(clock.now_ns() == 150);
  clock.set_ns(1'000);
  CHECK(clock.now_ns() == 1'000);
}
