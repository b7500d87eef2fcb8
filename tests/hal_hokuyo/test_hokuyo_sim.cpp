// The driver end to end against the simulated SCIP 2.0 sensor over a pseudo-terminal and
// over loopback TCP, with fault injection. Every scan handed out is compared with what the
// sensor sent; every fault must show in a counter. Waits are bounded polls, never sleeps.
#include <catch2/catch.hpp>

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <map>

#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/sim/sim_scip_server.hpp"
#include "footing/platform/monotonic_clock.hpp"

using namespace footing;
using namespace footing::hal::hokuyo;
using namespace footing::hal::sim;

namespace {

HokuyoConfig test_config() {
  HokuyoConfig c;
  c.tm_exchanges = 3;
  c.command_timeout_ns = 2 * kNsPerS;  // generous: qemu and sanitizers are slow
  c.stream_timeout_ns = 1 * kNsPerS;
  c.backoff_initial_ns = 20 * kNsPerMs;
  return c;
}

struct Rig {
  PatternRangeSource source;
  SimScipSensor sensor;
  std::unique_ptr<SimScipServer> server;
  platform::MonotonicClock clock;
  std::unique_ptr<HokuyoScanner> scanner;
  std::string dir;

  Rig(bool tcp, SimSensorModel model = {}, HokuyoConfig config = test_config()) : sensor(model, source) {
    char tmpl[] = "/tmp/footing-hokuyo-XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    dir = tmpl;
    std::unique_ptr<ByteTransport> t;
    if (tcp) {
      auto s = SimScipServer::serve_tcp(sensor, 0);
      REQUIRE(s.has_value());
      server = std::move(*s);
      t = std::make_unique<TcpTransport>("127.0.0.1", server->port());
    } else {
      auto s = SimScipServer::serve_pty(sensor, dir + "/ttyACM0");
      REQUIRE(s.has_value());
      server = std::move(*s);
      t = std::make_unique<SerialTransport>(dir + "/ttyACM0");
    }
    scanner = std::make_unique<HokuyoScanner>(std::move(t), clock, config);
  }
  ~Rig() {
    scanner->stop();
    server->stop();
    ::rmdir(dir.c_str());
  }

  // Reads until `n` scans arrived or `limit_ns` passed; checks each against the truth.
  int read_checked(int n, Nanoseconds limit_ns = 10 * kNsPerS) {
    LaserScan scan;
    int got = 0;
    const Nanoseconds end = clock.now_ns() + limit_ns;
    std::int64_t last_stamp = -1;
    while (got < n && clock.now_ns() < end) {
      auto r = scanner->read_scan(scan, 100 * kNsPerMs);
      if (!r || !*r) continue;
      ++got;
      CHECK(scan.sensor_stamp_ms >= last_stamp);
      last_stamp = scan.sensor_stamp_ms;
      check_against_truth(scan);
    }
    return got;
  }

  void check_against_truth(const LaserScan& scan) {
    const auto raw = static_cast<std::uint32_t>(scan.sensor_stamp_ms) & (kStampModulus - 1U);
    server->with_sensor([&](SimScipSensor& s) {
      const SentScan* truth = nullptr;
      for (const auto& t : s.sent()) {
        if (t.stamp_ms == raw && !t.corrupted) truth = &t;
      }
      REQUIRE(truth != nullptr);  // a corrupted scan must never come out
      REQUIRE(scan.steps.size() == truth->range_mm.size());
      bool all = true;
      for (std::size_t i = 0; i < scan.steps.size(); ++i) {
        const LaserStep& st = scan.steps[i];
        const std::uint32_t r = truth->range_mm[i];
        if (r < s.model().dmin_mm) {
          all = all && !st.valid() && range_code(st) == r && std::isnan(st.range_m);
        } else {
          all = all && st.valid() && std::lround(st.range_m * 1000.0F) == static_cast<long>(r);
        }
        if (!truth->intensity.empty()) all = all && st.intensity == static_cast<float>(truth->intensity[i]);
      }
      CHECK(all);
    });
  }
};

}  // namespace

TEST_CASE("driver streams verified scans from the simulated sensor over a pty") {
  Rig rig(false);
  REQUIRE(rig.scanner->start().has_value());
  CHECK(rig.scanner->info().product == "SOKUIKI Sensor TOP-URG UTM-30LX");
  CHECK(rig.scanner->info().serial == "SIM00001");
  CHECK(rig.scanner->info().ares == 1440);
  CHECK(rig.read_checked(10) == 10);
  const auto c = rig.scanner->counters();
  CHECK(c.scans_ok == 10);
  CHECK(c.bad_checksums == 0);
  CHECK(c.truncated_lines == 0);
  CHECK(c.reconnects == 0);
  CHECK(c.status_errors == 0);
}

TEST_CASE("driver streams over TCP, distance only, in a window with clusters") {
  HokuyoConfig cfg = test_config();
  cfg.with_intensity = false;
  cfg.first_step = 300;
  cfg.last_step = 779;
  cfg.cluster = 3;
  Rig rig(true, {}, cfg);
  REQUIRE(rig.scanner->start().has_value());
  LaserScan scan;
  CHECK(rig.read_checked(5) == 5);
  int got = 0;
  for (int i = 0; i < 100 && got == 0; ++i) {
    auto r = rig.scanner->read_scan(scan, 100 * kNsPerMs);
    if (r && *r) ++got;
  }
  REQUIRE(got == 1);
  REQUIRE(scan.steps.size() == 160);
  CHECK(scan.steps[0].step == 300);
  CHECK(scan.steps[1].step == 303);
  CHECK(std::isnan(scan.steps[0].intensity));
  // Step 301 is the middle of the first cluster; the front is step 540 at 0 rad.
  CHECK(scan.steps[0].angle_rad == Approx((301.0 - 540.0) * 2.0 * M_PI / 1440.0));
}

TEST_CASE("flipped bytes, bad checksums and truncated lines drop only their scans") {
  const bool tcp = GENERATE(false, true);
  Rig rig(tcp);
  REQUIRE(rig.scanner->start().has_value());
  REQUIRE(rig.read_checked(3) == 3);
  rig.server->with_sensor([](SimScipSensor& s) {
    for (int i = 0; i < 4; ++i) {
      s.inject(SimFault::flip_data_byte);
      s.inject(SimFault::bad_checksum);
      s.inject(SimFault::truncate_line);
    }
  });
  CHECK(rig.read_checked(15) == 15);
  const auto c = rig.scanner->counters();
  CHECK(c.bad_checksums + c.truncated_lines == 12);
  CHECK(c.truncated_lines >= 4);
  CHECK(c.bad_checksums >= 4);
  CHECK(c.scans_dropped == 12);
  CHECK(c.reconnects == 0);
}

TEST_CASE("a disconnect in the middle of a scan reconnects with the same configuration") {
  const bool tcp = GENERATE(false, true);
  HokuyoConfig cfg = test_config();
  cfg.first_step = 100;
  cfg.last_step = 900;
  Rig rig(tcp, {}, cfg);
  REQUIRE(rig.scanner->start().has_value());
  REQUIRE(rig.read_checked(3) == 3);
  rig.server->with_sensor([](SimScipSensor& s) { s.inject(SimFault::disconnect_mid_scan); });
  CHECK(rig.read_checked(10) == 10);
  const auto c = rig.scanner->counters();
  CHECK(c.reconnects == 1);
  CHECK(c.truncated_lines == 1);
  CHECK(c.scans_dropped == 1);
  CHECK(rig.server->disconnects() == 1);
  CHECK(rig.scanner->first_step() == 100);
  CHECK(rig.scanner->last_step() == 900);
}

TEST_CASE("a stream that goes silent times out and reconnects") {
  Rig rig(true);
  REQUIRE(rig.scanner->start().has_value());
  REQUIRE(rig.read_checked(2) == 2);
  rig.server->with_sensor([](SimScipSensor& s) { s.inject(SimFault::stall); });
  // Scans sent before the stall may still be in flight (slow under an emulator): read on
  // until the driver noticed the silence and reconnected, then expect the stream back.
  for (int i = 0; i < 100 && rig.scanner->counters().reconnects == 0; ++i) rig.read_checked(1, 100 * kNsPerMs);
  CHECK(rig.read_checked(3) == 3);
  const auto c = rig.scanner->counters();
  CHECK(c.reconnects == 1);
  CHECK(c.timeouts >= 1);
  CHECK(c.scans_dropped == 0);  // nothing arrived, nothing was cut
}

TEST_CASE("the 24-bit stamp is unwrapped across its wrap") {
  SimSensorModel m;
  m.initial_stamp_ms = kStampModulus - 150;
  Rig rig(false, m);
  REQUIRE(rig.scanner->start().has_value());
  LaserScan scan;
  std::int64_t last_ms = -1;
  Nanoseconds last_ns = 0;
  int got = 0;
  const Nanoseconds end = rig.clock.now_ns() + 10 * kNsPerS;
  while (got < 16 && rig.clock.now_ns() < end) {
    auto r = rig.scanner->read_scan(scan, 100 * kNsPerMs);
    if (!r || !*r) continue;
    ++got;
    CHECK(scan.sensor_stamp_ms > last_ms);
    CHECK(scan.host_stamp_ns > last_ns);
    last_ms = scan.sensor_stamp_ms;
    last_ns = scan.host_stamp_ns;
    rig.check_against_truth(scan);
  }
  REQUIRE(got == 16);
  CHECK(last_ms > static_cast<std::int64_t>(kStampModulus));
  CHECK(rig.scanner->counters().frozen_stamps == 0);
}

TEST_CASE("a frozen stamp is detected and counted") {
  Rig rig(false);
  REQUIRE(rig.scanner->start().has_value());
  REQUIRE(rig.read_checked(2) == 2);
  rig.server->with_sensor([](SimScipSensor& s) {
    s.inject(SimFault::freeze_stamp);
    s.inject(SimFault::freeze_stamp);
  });
  LaserScan scan;
  int got = 0;
  for (int i = 0; i < 100 && got < 6; ++i) {
    auto r = rig.scanner->read_scan(scan, 100 * kNsPerMs);
    if (r && *r) ++got;
  }
  CHECK(got == 6);
  CHECK(rig.scanner->counters().frozen_stamps == 2);
}

TEST_CASE("status replies 0E, 10 and 0L become named errors, counted") {
  SECTION("0E: undefined command -> unsupported") {
    Rig rig(false);
    rig.server->with_sensor([](SimScipSensor& s) { s.override_next("ME", "0E"); });
    const auto r = rig.scanner->start();
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error() == Error::unsupported);
    CHECK(rig.scanner->counters().status_errors == 1);
    CHECK(rig.scanner->last_status_error().name == "undefined_command");
    REQUIRE(rig.scanner->start().has_value());  // the caller may retry
    CHECK(rig.read_checked(3) == 3);
  }
  SECTION("10: denied in this state -> reset and retry") {
    Rig rig(true);
    rig.server->with_sensor([](SimScipSensor& s) { s.override_next("ME", "10"); });
    REQUIRE(rig.scanner->start().has_value());
    CHECK(rig.scanner->counters().status_errors == 1);
    CHECK(rig.scanner->last_status_error().name == "denied_in_this_state");
    CHECK(rig.read_checked(3) == 3);
  }
  SECTION("0L while streaming: QT, RS, BM, stream again") {
    Rig rig(false);
    REQUIRE(rig.scanner->start().has_value());
    REQUIRE(rig.read_checked(2) == 2);
    rig.server->with_sensor([](SimScipSensor& s) { s.inject(SimFault::abnormal); });
    CHECK(rig.read_checked(5) == 5);
    const auto c = rig.scanner->counters();
    CHECK(c.status_errors == 1);
    CHECK(c.scans_dropped == 1);
    CHECK(rig.scanner->last_status_error().name == "abnormal_state");
  }
  SECTION("a sensor without TM still streams") {
    SimSensorModel m;
    m.has_tm = false;
    Rig rig(false, m);
    REQUIRE(rig.scanner->start().has_value());
    CHECK(rig.read_checked(3) == 3);
    CHECK(rig.scanner->counters().status_errors == 1);  // the refused TM0
  }
}
