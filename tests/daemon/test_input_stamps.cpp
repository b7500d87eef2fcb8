// Issue 18: stamps from outside (a replayed recording, frames on the bus) reach the CAN
// monitor unchecked; its arithmetic must not overflow for any value. Under the asan
// preset (UBSan, no recovery) an overflow fails this test; on any build the monitor must
// keep receiving and deciding.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <limits>

#include "footing/core/time_math.hpp"
#include "footing/daemon/can_monitor.hpp"
#include "footing/hal/sim_can/sim_can_bus.hpp"
#include "footing/platform/log.hpp"

using namespace footing;

namespace {

struct NullFd {
  int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  ~NullFd() { ::close(fd); }
};

}  // namespace

TEST_CASE("the CAN monitor takes any stamps: INT64_MAX, INT64_MIN, backwards", "[daemon][input]") {
  constexpr Nanoseconds kMax = std::numeric_limits<Nanoseconds>::max();
  constexpr Nanoseconds kMin = std::numeric_limits<Nanoseconds>::min();
  const Nanoseconds first =
      GENERATE(std::numeric_limits<Nanoseconds>::min(), Nanoseconds{-1}, Nanoseconds{0},
               std::numeric_limits<Nanoseconds>::max() - 1, std::numeric_limits<Nanoseconds>::max());
  SimClock clock(0);
  clock.set_ns(first > 0 ? first : 0);
  hal::SimCanWire wire(clock);
  NullFd null;
  platform::Logger log(clock, {.level = platform::LogLevel::error, .stderr_fd = null.fd});
  daemon::CanMonitor monitor(wire, log);
  hal::SimCanBus sender(wire, 16);
  REQUIRE(sender.open());
  hal::CanFrame f;
  f.id = 0x100;
  f.len = 8;
  std::uint64_t sent = 0;
  for (Nanoseconds now : {first, kMax, kMin, Nanoseconds{0}, kMax, kMax - 1, kMin + 1}) {
    REQUIRE(sender.send(f));  // the wire stamps it with the clock (up to INT64_MAX)
    ++sent;
    monitor.poll(now);
    CHECK(monitor.frames() == sent);
  }
}

TEST_CASE("saturating stamp helpers clamp instead of overflowing", "[daemon][input]") {
  constexpr Nanoseconds kMax = std::numeric_limits<Nanoseconds>::max();
  constexpr Nanoseconds kMin = std::numeric_limits<Nanoseconds>::min();
  STATIC_REQUIRE(saturating_add_ns(kMax, 1) == kMax);
  STATIC_REQUIRE(saturating_add_ns(kMin, -1) == kMin);
  STATIC_REQUIRE(saturating_sub_ns(kMax, -1) == kMax);
  STATIC_REQUIRE(saturating_sub_ns(kMin, 1) == kMin);
  STATIC_REQUIRE(saturating_sub_ns(5, 7) == -2);
  STATIC_REQUIRE(!checked_add_ns(kMax, 1).has_value());
  STATIC_REQUIRE(!checked_mul_ns(kMax / 2 + 1, 2).has_value());
  STATIC_REQUIRE(stamp_from_seconds_micros(4'000'000'000, 0) == kMaxStampNs);
  STATIC_REQUIRE(!stamp_from_seconds_micros(4'000'000'000, 1).has_value());
  STATIC_REQUIRE(!stamp_from_seconds_micros(1, -1).has_value());
  STATIC_REQUIRE(!stamp_from_seconds_micros(1, 1'000'000).has_value());
  STATIC_REQUIRE(!stamp_from_seconds_micros(9'223'372'037, 0).has_value());
  CHECK(saturating_ns_from_double(1e300) == kMax);
  CHECK(saturating_ns_from_double(-1e300) == kMin);
  CHECK(saturating_ns_from_double(std::numeric_limits<double>::quiet_NaN()) == 0);
  CHECK(saturating_ns_from_double(-2.5) == -3);
  // The sum and the difference of any two in-range stamps fit.
  STATIC_REQUIRE(checked_add_ns(kMaxStampNs, kMaxStampNs).has_value());
  STATIC_REQUIRE(checked_sub_ns(-kMaxStampNs, kMaxStampNs).has_value());
}
