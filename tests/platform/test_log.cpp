// Structured logger: logfmt lines, per-site rate limit with suppressed counts, the
// journal's native datagram protocol, the stderr fallback, and no allocation per line.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "alloc_counter.hpp"
#include "footing/core/clock.hpp"
#include "footing/platform/log.hpp"

using namespace footing;
using namespace footing::platform;

namespace {

struct Pipe {
  int r = -1, w = -1;
  Pipe() {
    int fds[2];
    REQUIRE(::pipe2(fds, O_NONBLOCK | O_CLOEXEC) == 0);
    r = fds[0];
    w = fds[1];
  }
  ~Pipe() {
    ::close(r);
    ::close(w);
  }
  std::string drain() const {
    std::string out;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(r, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
};

std::size_t count_lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n' ? 1U : 0U;
  return n;
}

}  // namespace

TEST_CASE("a line is logfmt with time, level, site, message and typed fields", "[log]") {
  SimClock clock(12 * kNsPerS + 345'678'000);
  Pipe p;
  Logger log(clock, {.level = LogLevel::info, .stderr_fd = p.w});
  LogSite site("laser.lost");
  log.log(site, LogLevel::warn, "no scan within the timeout",
          {{"timeout_ms", 500}, {"ratio", 0.25}, {"device", "/dev/hokuyo"}, {"ok", false}, {"n", 7U},
           {"note", "has \"quotes\" and spaces"}});
  CHECK(p.drain() ==
        "t=12.345678 level=warn site=laser.lost msg=\"no scan within the timeout\" timeout_ms=500 ratio=0.25 "
        "device=/dev/hokuyo ok=false n=7 note=\"has \\\"quotes\\\" and spaces\"\n");
  CHECK(log.counters().written == 1);
}

TEST_CASE("lines below the level are dropped and not counted as suppressed", "[log]") {
  SimClock clock;
  Pipe p;
  Logger log(clock, {.level = LogLevel::warn, .stderr_fd = p.w});
  FOOTING_LOG(log, LogLevel::info, "test.info", "hidden");
  FOOTING_LOG(log, LogLevel::debug, "test.debug", "hidden", {"x", 1});
  FOOTING_LOG(log, LogLevel::error, "test.error", "shown");
  const std::string out = p.drain();
  CHECK(count_lines(out) == 1);
  CHECK(out.find("level=error site=test.error msg=shown") != std::string::npos);
  CHECK(log.counters().suppressed == 0);
}

TEST_CASE("each site has a token bucket; suppressed lines are counted and reported", "[log]") {
  SimClock clock;
  Pipe p;
  Logger log(clock, {.rate_limit_per_s = 2.0, .burst = 3, .stderr_fd = p.w});
  LogSite noisy("can.tx_error");
  LogSite quiet("camera.lost");
  for (int i = 0; i < 10; ++i) log.log(noisy, LogLevel::warn, "tx failed", {{"i", i}});
  log.log(quiet, LogLevel::warn, "other site is not limited by the first");
  std::string out = p.drain();
  CHECK(count_lines(out) == 4);  // 3 of the burst + the other site
  CHECK(out.find("i=2") != std::string::npos);
  CHECK(out.find("i=3") == std::string::npos);
  CHECK(log.counters().suppressed == 7);

  clock.advance_ns(kNsPerS / 4);  // half a token: still limited
  log.log(noisy, LogLevel::warn, "tx failed", {{"i", 10}});
  CHECK(p.drain().empty());
  clock.advance_ns(kNsPerS / 4);  // one token
  log.log(noisy, LogLevel::warn, "tx failed", {{"i", 11}});
  out = p.drain();
  CHECK(out.find("i=11 suppressed=8\n") != std::string::npos);
  log.log(noisy, LogLevel::warn, "tx failed", {{"i", 12}});  // bucket empty again
  CHECK(p.drain().empty());
  clock.advance_ns(100 * kNsPerS);  // refills only up to the burst
  for (int i = 0; i < 5; ++i) log.log(noisy, LogLevel::warn, "tx failed");
  CHECK(count_lines(p.drain()) == 3);
}

TEST_CASE("over-long lines are truncated, marked and counted", "[log]") {
  SimClock clock;
  Pipe p;
  Logger log(clock, {.stderr_fd = p.w});
  LogSite site("test.long");
  const std::string big(5000, 'x');
  log.log(site, LogLevel::info, big);
  const std::string out = p.drain();
  CHECK(out.size() == Logger::kMaxLine);
  CHECK(out.substr(out.size() - 4) == "...\n");
  CHECK(log.counters().truncated == 1);
}

TEST_CASE("the journal sink speaks the native datagram protocol", "[log]") {
  const std::string path = (std::filesystem::temp_directory_path() / ("footing-journal-" + std::to_string(::getpid()))).string();
  ::unlink(path.c_str());
  const int server = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  REQUIRE(server >= 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  REQUIRE(::bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);

  SimClock clock;
  Pipe p;
  Logger log(clock, {.sink = LogSink::journal, .journal_socket = path, .stderr_fd = p.w});
  LogSite site("laser.lost");
  log.log(site, LogLevel::warn, "laser lost", {{"timeout_ms", 500}, {"device", "multi\nline"}});
  char buf[4096];
  const ssize_t n = ::recv(server, buf, sizeof buf, MSG_DONTWAIT);
  REQUIRE(n > 0);
  const std::string dgram(buf, static_cast<std::size_t>(n));
  CHECK(dgram ==
        "PRIORITY=4\nSYSLOG_IDENTIFIER=footingd\nFOOTING_SITE=laser.lost\n"
        "MESSAGE=level=warn site=laser.lost msg=\"laser lost\" timeout_ms=500 device=\"multi line\"\n"
        "TIMEOUT_MS=500\nDEVICE=multi line\n");
  CHECK(p.drain().empty());
  CHECK(log.counters().written == 1);

  // The journal goes away: lines fall back to stderr, counted.
  ::close(server);
  ::unlink(path.c_str());
  log.log(site, LogLevel::error, "still here");
  CHECK(p.drain().find("level=error site=laser.lost msg=\"still here\"") != std::string::npos);
  CHECK(log.counters().journal_fallbacks == 1);
  CHECK(log.counters().written == 2);
}

TEST_CASE("logging allocates nothing", "[log][alloc]") {
  SimClock clock;
  Pipe p;
  Logger log(clock, {.rate_limit_per_s = 1000.0, .burst = 1000, .stderr_fd = p.w});
  LogSite site("test.alloc");
  log.log(site, LogLevel::info, "warm-up");
  (void)p.drain();
  footing::test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    log.log(site, LogLevel::info, "cycle", {{"i", i}, {"x", 1.5}, {"s", "a string value"}});
    FOOTING_LOG(log, LogLevel::warn, "test.macro", "macro site", {"i", i});
  }
  CHECK(counter.allocations() == 0);
  CHECK(log.counters().written == 201);
}

// footingd's live view taps the logger (platform/daemon/live_publisher.hpp).
TEST_CASE("a log tap sees every written line: stamp, level, site, message and fields, without allocating",
          "[log]") {
  struct Tap final : LogTap {
    void on_line(Nanoseconds t, LogLevel l, std::string_view s, std::string_view x) noexcept override {
      ++lines;
      stamp = t;
      level = l;
      std::snprintf(site, sizeof site, "%.*s", static_cast<int>(s.size()), s.data());
      std::snprintf(text, sizeof text, "%.*s", static_cast<int>(x.size()), x.data());
    }
    int lines = 0;
    Nanoseconds stamp = 0;
    LogLevel level = LogLevel::debug;
    char site[64] = {};
    char text[256] = {};
  };
  SimClock clock(7 * kNsPerS);
  Pipe p;
  Logger log(clock, {.level = LogLevel::info, .burst = 1, .stderr_fd = p.w});
  Tap tap;
  log.set_tap(&tap);
  LogSite site("can.health");
  footing::test::AllocationCounter counter;
  log.log(site, LogLevel::warn, "CAN trouble", {{"bus_off", 1U}, {"why", "two words"}});
  CHECK(counter.allocations() == 0);
  log.log(site, LogLevel::warn, "over the rate limit");  // suppressed: the tap does not see it
  LogSite debug_site("x.debug");
  log.log(debug_site, LogLevel::debug, "below the level");
  CHECK(tap.lines == 1);
  CHECK(tap.stamp == 7 * kNsPerS);
  CHECK(tap.level == LogLevel::warn);
  CHECK(std::string(tap.site) == "can.health");
  CHECK(std::string(tap.text) == "CAN trouble bus_off=1 why=\"two words\"");
  log.set_tap(nullptr);
  log.log(debug_site, LogLevel::error, "after the tap went");
  CHECK(tap.lines == 1);
  (void)p.drain();
}
