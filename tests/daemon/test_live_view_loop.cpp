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
#include "eventually.hpp"
#include "footing/daemon/composition_root.hpp"
#include "footing/platform/config.hpp"
#include "ws_test_client.hpp"

namespace fs = std::filesystem;
using namespace footing;
using namespace footing::platform;
using footing::daemon::CompositionRoot;

using footing::test::eventually;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";

// A camera frame of one colour, as the camera thread would queue it.
void produce_frame(CompositionRoot& root, Nanoseconds stamp_ns, std::uint64_t sequence, std::uint8_t r,
                   std::uint8_t g, std::uint8_t b) {
  ImageRgb8& im = root.frames().producer_slot().image;
  im.stamp_ns = stamp_ns;
  im.sequence = sequence;
  for (std::size_t i = 0; i + 2 < im.data.size(); i += 3) {
    im.data[i] = r;
    im.data[i + 1] = g;
    im.data[i + 2] = b;
  }
  (void)root.frames().publish();
}

std::string subscribe_all(std::size_t channels) {
  std::string s = R"({"op":"subscribe","subscriptions":[)";
  for (std::size_t i = 1; i <= channels; ++i) {
    s += (i > 1 ? "," : "") + std::string(R"({"id":)") + std::to_string(i) + R"(,"channelId":)" +
         std::to_string(i) + "}";
  }
  return s + "]}";
}

constexpr std::size_t kLiveChannels = 9;  // live_publisher.hpp

void produce_scan(CompositionRoot& root, Nanoseconds stamp_ns, std::uint64_t index) {
  LaserScan& s = root.scans().producer_slot();
  s.scan_index = index;
  s.host_stamp_ns = stamp_ns;
  s.steps.resize(footing::kUtm30lxStepCount);
  for (std::size_t i = 0; i < s.steps.size(); ++i) s.steps[i].range_m = 1.0F + static_cast<float>(i) * 0.001F;
  (void)root.scans().publish();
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
  REQUIRE(live->server().channel_count() == kLiveChannels);

  live_view::test::TestClient viewer;
  live_view::test::TestClient::Options small;
  small.receive_buffer_bytes = 4096;
  REQUIRE(viewer.connect(live->port(), small) == 101);
  REQUIRE(viewer.send_text(subscribe_all(kLiveChannels)));
  REQUIRE(eventually([&] {
    const auto c = live->server().clients();
    return c.size() == 1 && c[0].subscriptions == kLiveChannels;
  }));
  // From here the viewer reads nothing.

  std::uint64_t index = 0;
  auto cycle = [&] {
    clock.advance_ns(r.period_ns());
    produce_scan(r, clock.now_ns(), index);
    // A camera frame now and then (the pipeline segments each: slow under sanitizers).
    if (index % 50 == 0) produce_frame(r, clock.now_ns(), index, 90, 140, 60);
    ++index;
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
  // Every channel had something to send (the map and the overlay at their slower rates too).
  // (The points, channel 5, only when a scan was placed: these scans have no tilt index.)
  for (std::size_t id = 1; id <= kLiveChannels; ++id) {
    INFO("channel " << id);
    const bool no_points = id == 5 && r.pipeline()->counters().points == 0;
    CHECK(
        (live->server().channel_counters(static_cast<live_view::ChannelId>(id)).published > 0 || no_points));
  }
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
