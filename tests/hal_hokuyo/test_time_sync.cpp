// Stamp unwrapping and the sensor-to-host clock model, on scripted clocks with offset,
// drift and arrival jitter.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>

#include "footing/hal/hokuyo/time_sync.hpp"

using namespace footing::hal::hokuyo;

TEST_CASE("24-bit stamps unwrap across the wrap and never go back") {
  StampUnwrapper u;
  CHECK(u.unwrap(kStampModulus - 30) == kStampModulus - 30);
  CHECK(u.unwrap(kStampModulus - 5) == kStampModulus - 5);
  CHECK(u.unwrap(20) == static_cast<std::int64_t>(kStampModulus) + 20);
  CHECK(u.unwrap(45) == static_cast<std::int64_t>(kStampModulus) + 45);
  // Two full wraps later (4 h 39 min each), still counting.
  std::int64_t v = 0;
  for (std::uint32_t t = 45; t < 45 + 2 * kStampModulus; t += 1'000'000) v = u.unwrap(t & (kStampModulus - 1));
  CHECK(v > 2 * static_cast<std::int64_t>(kStampModulus));
  CHECK(u.discontinuities() == 0);
  // A sensor reset (stamp jumps back): hold, count, resume from there.
  const std::int64_t before = u.unwrap(5'000'000);
  CHECK(u.unwrap(100) == before);
  CHECK(u.unwrap(125) == before + 25);
  CHECK(u.discontinuities() == 1);
}

namespace {

// A sensor whose clock runs `drift_ppm` fast and started `offset_ns` before host 0.
struct FakeSensor {
  double drift_ppm;
  std::int64_t offset_ns;
  [[nodiscard]] std::int64_t ms_at(std::int64_t host_ns) const {
    const double t = static_cast<double>(host_ns + offset_ns) * (1.0 + drift_ppm * 1e-6);
    return static_cast<std::int64_t>(std::floor(t / 1e6));
  }
  // Host time at which the sensor's clock showed exactly `ms`.
  [[nodiscard]] double host_of(std::int64_t ms) const {
    return static_cast<double>(ms) * 1e6 / (1.0 + drift_ppm * 1e-6) - static_cast<double>(offset_ns);
  }
};

}  // namespace

TEST_CASE("offset and drift are estimated from TM exchanges and scan arrivals") {
  const double drift = GENERATE(-80.0, 0.0, 120.0);
  const FakeSensor sensor{drift, 3'600'000'000'123LL};
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int64_t> jitter(0, 3'000'000);  // 0..3 ms of USB delay
  SensorClockModel model;

  // TM exchanges at start: 1 ms each way, plus jitter.
  std::int64_t host = 1'000'000'000;
  for (int i = 0; i < 10; ++i) {
    const std::int64_t sent = host;
    const std::int64_t read_at = sent + 1'000'000 + jitter(rng) / 3;
    const std::int64_t received = read_at + 1'000'000 + jitter(rng) / 3;
    model.add_exchange(sent, sensor.ms_at(read_at), received);
    host = received + 2'000'000;
  }
  REQUIRE(model.synced());

  // 5 minutes of scans every 25 ms; each arrives 2 ms (transfer of 6.7 kB) + jitter late.
  double worst_ms = 0;
  for (int k = 0; k < 12'000; ++k) {
    host += 25'000'000;
    const std::int64_t stamp = sensor.ms_at(host);
    const std::int64_t arrival = host + 2'000'000 + jitter(rng);
    model.add_arrival(stamp, arrival);
    if (k > 400) {  // after 10 s, the model must hold
      const double err = std::abs(static_cast<double>(model.to_host_ns(stamp)) - sensor.host_of(stamp)) / 1e6;
      worst_ms = std::max(worst_ms, err);
    }
  }
  INFO("drift " << drift << " ppm, worst error " << worst_ms << " ms, estimate " << model.drift_ppm());
  CHECK(worst_ms < 1.5);
  CHECK(model.drift_ppm() == Approx(drift).margin(10.0));
}

TEST_CASE("without TM the model still tracks drift from arrivals") {
  const FakeSensor sensor{50.0, 42'000'000};
  SensorClockModel model;
  std::int64_t host = 0;
  for (int k = 0; k < 8000; ++k) {
    host += 25'000'000;
    model.add_arrival(sensor.ms_at(host), host + 2'000'000 + (k % 7) * 300'000);
  }
  CHECK(model.drift_ppm() == Approx(50.0).margin(10.0));
  const std::int64_t stamp = sensor.ms_at(host);
  // No TM: the link latency is unknown, so stamps sit on the earliest arrivals.
  const double err_ms = (static_cast<double>(model.to_host_ns(stamp)) - sensor.host_of(stamp)) / 1e6;
  CHECK(err_ms > 0.0);
  CHECK(err_ms < 3.5);
}
