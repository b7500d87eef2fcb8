// Replays the sensor side of the real captures over a pseudo-terminal: byte-exact, in the
// chunks the original driver read them. (1) The serial transport + parser decode all
// three captures exactly. (2) The full driver runs its handshake against a responder that
// answers each command with the UTM-30LX's recorded reply (BM answered 02, and 0E for
// commands the capture does not contain, e.g. QT and TM) and hands out the recorded scan.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include "capture.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/hokuyo/scip_parser.hpp"
#include "footing/platform/monotonic_clock.hpp"

using namespace footing;
using namespace footing::hal::hokuyo;

namespace {

struct Pty {
  int master = -1;
  int keep = -1;
  std::string path;
  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    REQUIRE(master >= 0);
    REQUIRE(::grantpt(master) == 0);
    REQUIRE(::unlockpt(master) == 0);
    path = ::ptsname(master);
    keep = ::open(path.c_str(), O_RDWR | O_NOCTTY);
    REQUIRE(keep >= 0);
    termios t{};
    ::tcgetattr(keep, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(keep, TCSANOW, &t);
  }
  ~Pty() {
    ::close(keep);
    ::close(master);
  }
};

void write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0) {
      pollfd pf{fd, POLLOUT, 0};
      ::poll(&pf, 1, 10);
      continue;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

TEST_CASE("real captures decode exactly through a pty and the serial transport") {
  struct Expect {
    const char* file;
    std::size_t replies;
    std::uint32_t stamp_ms;
    std::size_t values;
    std::uint64_t range_sum;
  };
  const Expect cases[] = {
      {"example_utm_30lx.logr", 10, 4821609, 1081, 1287760},
      {"example_uxm_30lx_e.logr", 21, 3293169, 761, 1275747},
      {"example_urg_04lx.logr", 9, 6968830, 682, 656336},
  };
  for (const Expect& e : cases) {
    INFO(e.file);
    const auto records = footing::test::read_capture(e.file);
    REQUIRE(!records.empty());
    Pty pty;
    SerialTransport transport(pty.path);
    REQUIRE(transport.open(kNsPerS).has_value());
    std::thread writer([&] {
      for (const auto& r : records) write_all(pty.master, r.bytes.data(), r.bytes.size());
    });
    ScipParser parser;
    std::array<std::uint8_t, 256> buf{};
    std::size_t replies = 0, scans = 0, faults = 0;
    ScipScanView last{};
    std::uint64_t sum = 0;
    // Read until the scan is complete or the line has been silent for 5 s. (Counting reads
    // instead fails when the writer is slow: a read returns as soon as 2 bytes are there.)
    for (int idle = 0; idle < 50 && scans == 0;) {
      auto n = transport.read(buf, 100 * kNsPerMs);
      REQUIRE(n.has_value());
      idle = *n == 0 ? idle + 1 : 0;
      std::span<const std::uint8_t> chunk(buf.data(), *n);
      while (!chunk.empty()) {
        ScipEvent ev{};
        chunk = chunk.subspan(parser.feed(chunk, ev));
        if (ev == ScipEvent::reply) ++replies;
        if (ev == ScipEvent::fault) ++faults;
        if (ev == ScipEvent::scan) {
          ++scans;
          last = parser.scan();
          sum = 0;
          for (auto v : last.range_mm) sum += v;
        }
      }
    }
    writer.join();
    CHECK(faults == 0);
    CHECK(replies == e.replies);
    REQUIRE(scans == 1);
    CHECK(last.stamp_ms == e.stamp_ms);
    CHECK(last.range_mm.size() == e.values);
    CHECK(sum == e.range_sum);
  }
}

TEST_CASE("the driver's handshake and ME stream against the recorded UTM-30LX replies") {
  const auto stream = footing::test::capture_stream("example_utm_30lx.logr");
  const std::string all(stream.begin(), stream.end());
  // The capture's reply blocks, each ending in "\n\n".
  std::vector<std::string> blocks;
  for (std::size_t at = 0; at < all.size();) {
    const auto end = all.find("\n\n", at);
    if (end == std::string::npos) break;
    blocks.push_back(all.substr(at, end + 2 - at));
    at = end + 2;
  }
  REQUIRE(blocks.size() == 11);

  Pty pty;
  std::atomic<bool> stop{false};
  std::vector<std::string> heard;
  std::thread responder([&] {
    std::string line;
    std::vector<bool> used(blocks.size(), false);
    std::array<char, 64> buf{};
    while (!stop) {
      pollfd p{pty.master, POLLIN, 0};
      if (::poll(&p, 1, 5) <= 0) continue;
      const ssize_t n = ::read(pty.master, buf.data(), buf.size());
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[static_cast<std::size_t>(i)] != '\n') {
          line.push_back(buf[static_cast<std::size_t>(i)]);
          continue;
        }
        heard.push_back(line);
        std::string out;
        for (std::size_t b = 0; b < blocks.size(); ++b) {
          const std::string echo = blocks[b].substr(0, blocks[b].find('\n'));
          const bool match = echo == line || (line.rfind("ME", 0) == 0 && echo.rfind("ME", 0) == 0);
          if (match && !used[b]) {
            used[b] = true;
            out += blocks[b];
            // The ME acknowledgement is followed by the scan.
            if (line.rfind("ME", 0) != 0) break;
          }
        }
        if (out.empty()) {
          for (const auto& b : blocks) {
            if (b.substr(0, b.find('\n')) == line) out = b;  // asked again: same answer
          }
        }
        if (out.empty()) out = line + "\n0Ee\n\n";  // 'e': the checksum of "0E"
        write_all(pty.master, reinterpret_cast<const std::uint8_t*>(out.data()), out.size());
        line.clear();
      }
    }
  });

  platform::MonotonicClock clock;
  HokuyoConfig cfg;
  cfg.command_timeout_ns = 2 * kNsPerS;
  cfg.stream_timeout_ns = 5 * kNsPerS;
  HokuyoScanner scanner(std::make_unique<SerialTransport>(pty.path), clock, cfg);
  const auto started = scanner.start();
  REQUIRE(started.has_value());
  CHECK(scanner.info().firmware == "P.1.05(17/Apr./2009)");
  CHECK(scanner.info().serial == "00903971");
  CHECK(scanner.info().dmin_mm == 23);
  CHECK(scanner.info().state == "Sensor works well.");
  LaserScan scan;
  bool got = false;
  for (int i = 0; i < 50 && !got; ++i) {
    auto r = scanner.read_scan(scan, 100 * kNsPerMs);
    REQUIRE(r.has_value());
    got = *r;
  }
  stop = true;
  responder.join();
  REQUIRE(got);
  CHECK(scan.sensor_stamp_ms == 4821609);
  REQUIRE(scan.steps.size() == 1081);
  double range_sum_mm = 0, intensity_sum = 0;
  for (const auto& s : scan.steps) {
    REQUIRE(s.valid());
    range_sum_mm += std::round(static_cast<double>(s.range_m) * 1000.0);
    intensity_sum += static_cast<double>(s.intensity);
  }
  CHECK(range_sum_mm == 1287760.0);
  CHECK(intensity_sum == 2602800.0);
  CHECK(scan.steps[540].angle_rad == 0.0F);
  CHECK(scan.steps[0].angle_rad == Approx(-135.0 * M_PI / 180.0));
  CHECK(scan.steps[1080].angle_rad == Approx(135.0 * M_PI / 180.0));
  CHECK(scan.step_period_ns == 25'000'000 / 1440);
  // What the driver said: QT first, identification, TM refused (0E), BM answered 02.
  REQUIRE(heard.size() >= 6);
  CHECK(heard[0] == "QT");
  CHECK(heard[1] == "VV");
  CHECK(heard[2] == "PP");
  CHECK(heard[3] == "II");
  CHECK(heard[4] == "TM0");
  CHECK(heard[5] == "BM");
  CHECK(heard.back() == "ME0000108001000");
  const auto c = scanner.counters();
  CHECK(c.scans_ok == 1);
  CHECK(c.bad_checksums == 0);
  CHECK(c.truncated_lines == 0);
  CHECK(c.status_errors == 1);  // the TM0 the capture cannot answer
}
