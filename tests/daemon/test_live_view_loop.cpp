// The loop with the live view on and a viewer that subscribed to every channel and never
// reads: the loop's thread still allocates nothing per cycle, everything it publishes is
// accounted for (queued, or refused and counted), and the viewer's losses are counted.
// (The server's thread allocates: it is not a real-time thread.)
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "alloc_counter.hpp"
#include "footing/daemon/composition_root.hpp"
#include "footing/platform/config.hpp"
#include "ws_test_client.hpp"

namespace fs = std::filesystem;
using namespace footing;
using namespace footing::platform;
using footing::daemon::CompositionRoot;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";

void produce_scan(CompositionRoot& root, Nanoseconds stamp_ns, std::uint64_t index) {
  LaserScan& s = root.scans().producer_slot();
  s.scan_index = index;
  s.host_stamp_ns = stamp_ns;
  s.steps.resize(footing::kUtm30lxStepCount);
  for (std::size_t i = 0; i < s.steps.size(); ++i) s.steps[i].range_m = 1.0F + static_cast<float>(i) * 0.001F;
  (void)root.scans().publish();
}

template <typename F>
bool eventually(F&& condition) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

}  // namespace

TEST_CASE("with the live view on and a viewer that never reads, the loop allocates nothing per cycle",
          "[daemon][alloc][live_view]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  auto loaded = load_config_file(kExamples / "sim.yaml");
  REQUIRE(loaded.has_value());
  DaemonConfig cfg = *loaded;
  cfg.health.camera_timeout_ms = 500;
  cfg.live_view.enabled = true;
  cfg.live_view.port = 0;
  cfg.live_view.max_rate_hz = 100;
  cfg.live_view.client_buffer_kib = 16;
  SimClock clock(kNsPerS);
  const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  Logger log(clock, {.level = LogLevel::debug, .stderr_fd = null_fd});
  auto root = CompositionRoot::build(cfg, clock, log, {.devices = footing::daemon::Devices::pipeline});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  const daemon::LivePublisher* live = r.live_view();
  REQUIRE(live != nullptr);
  REQUIRE(live->server().channel_count() == 4);

  live_view::test::TestClient viewer;
  live_view::test::TestClient::Options small;
  small.receive_buffer_bytes = 4096;
  REQUIRE(viewer.connect(live->port(), small) == 101);
  REQUIRE(
      viewer.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":2},)"
                       R"({"id":3,"channelId":3},{"id":4,"channelId":4}]})"));
  REQUIRE(eventually([&] {
    const auto c = live->server().clients();
    return c.size() == 1 && c[0].subscriptions == 4;
  }));
  // From here the viewer reads nothing.

  std::uint64_t index = 0;
  auto cycle = [&] {
    clock.advance_ns(r.period_ns());
    produce_scan(r, clock.now_ns(), index++);
    r.run_cycle(clock.now_ns());
  };
  for (int i = 0; i < 20; ++i) cycle();  // warm-up
  footing::test::AllocationCounter counter;
  std::uint64_t worst = 0;
  for (int i = 0; i < 3000; ++i) {
    counter.mark();
    cycle();
    worst = std::max(worst, counter.allocations());
    // Let the server's thread run now and then, so the viewer's buffers fill.
    if (i % 50 == 0) std::this_thread::yield();
  }
  CHECK(worst == 0);
  const auto pc = live->counters();
  CHECK(pc.published > 0);
  // Everything published reached a queue or was refused and counted.
  const auto sc = live->server().counters();
  CHECK(pc.refused == sc.dropped_queue);
  CHECK(eventually([&] { return live->server().counters().dropped_slow_client > 0; }));
  const auto clients = live->server().clients();
  REQUIRE(clients.size() == 1);
  CHECK(clients[0].dropped > 0);
  root->reset();
  ::close(null_fd);
}
