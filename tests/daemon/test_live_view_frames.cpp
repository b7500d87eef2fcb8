// The live view's camera overlay is made from the publisher's own copy of the frame,
// taken when the loop takes it: the frame's slot goes back to the camera thread at the
// next cycle, and what the camera thread then writes into it must never reach a viewer
// as the overlay of the old frame. Deterministic: the test plays the camera thread
// (it rewrites the slot the loop took, between cycles) and a viewer that reads.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <turbojpeg.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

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

std::vector<unsigned char> base64_decode(const std::string& in) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : in) {
    const std::size_t v = kAlphabet.find(c);
    if (v == std::string::npos) continue;  // '=' padding
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFFU));
    }
  }
  return out;
}

struct Rgb {
  int r = 0, g = 0, b = 0;
};

// The centre pixel of a JPEG.
Rgb centre_of(const std::vector<unsigned char>& jpeg) {
  tjhandle h = tjInitDecompress();
  REQUIRE(h != nullptr);
  int w = 0, ht = 0, sub = 0, cs = 0;
  REQUIRE(tjDecompressHeader3(h, jpeg.data(), jpeg.size(), &w, &ht, &sub, &cs) == 0);
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(ht) * 3);
  REQUIRE(tjDecompress2(h, jpeg.data(), jpeg.size(), px.data(), w, 0, ht, TJPF_RGB, 0) == 0);
  tjDestroy(h);
  const std::size_t at =
      (static_cast<std::size_t>(ht / 2) * static_cast<std::size_t>(w) + static_cast<std::size_t>(w / 2)) * 3;
  return {px[at], px[at + 1], px[at + 2]};
}

void fill(ImageRgb8& im, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  for (std::size_t i = 0; i + 2 < im.data.size(); i += 3) {
    im.data[i] = r;
    im.data[i + 1] = g;
    im.data[i + 2] = b;
  }
}

}  // namespace

TEST_CASE(
    "the live overlay shows the frame the loop took, not what the camera thread later writes into its slot",
    "[daemon][live_view]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  auto loaded = load_config_file(kExamples / "sim.yaml");
  REQUIRE(loaded.has_value());
  DaemonConfig cfg = *loaded;
  cfg.live_view.enabled = true;
  cfg.live_view.port = 0;
  SimClock clock(kNsPerS);
  const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  Logger log(clock, {.level = LogLevel::info, .stderr_fd = null_fd});
  auto root = CompositionRoot::build(cfg, clock, log, {.devices = footing::daemon::Devices::pipeline});
  REQUIRE(root.has_value());
  CompositionRoot& r = **root;
  const daemon::LivePublisher* live = r.live_view();
  REQUIRE(live != nullptr);

  // A viewer of /camera/overlay only (channel 3: live_publisher.hpp's order).
  live_view::test::TestClient viewer;
  REQUIRE(viewer.connect(live->port(), {}) == 101);
  live_view::test::Frame f;
  REQUIRE(viewer.read(f));  // serverInfo
  REQUIRE(viewer.read(f));  // advertise
  const auto adv = nlohmann::json::parse(f.payload);
  REQUIRE(adv["channels"][2]["topic"] == "/camera/overlay");
  REQUIRE(viewer.send_text(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":3}]})"));
  REQUIRE(eventually([&] {
    const auto c = live->server().clients();
    return c.size() == 1 && c[0].subscriptions == 1;
  }));

  // One red frame, taken by the loop (the overlay is due at once: sent red).
  ImageRgb8& slot = r.frames().producer_slot().image;
  slot.stamp_ns = clock.now_ns();
  slot.sequence = 1;
  fill(slot, 220, 30, 30);
  REQUIRE(r.frames().publish());
  clock.advance_ns(r.period_ns());
  r.run_cycle(clock.now_ns());
  REQUIRE(r.last_image() == &slot);
  // The camera thread gets the slot back and writes its next frame into it (blue); no
  // new frame is published, so the loop's newest frame is still the red one.
  clock.advance_ns(r.period_ns());
  r.run_cycle(clock.now_ns());  // releases the slot
  fill(slot, 30, 30, 220);
  // Cycles until the overlay is due again (2 Hz).
  const Nanoseconds until = clock.now_ns() + kNsPerS;
  while (clock.now_ns() < until) {
    clock.advance_ns(r.period_ns());
    r.run_cycle(clock.now_ns());
  }

  std::vector<Rgb> seen;
  while (seen.size() < 2) {
    REQUIRE(viewer.read(f));
    REQUIRE(f.opcode == 2);  // Message Data: opcode, subscription id, stamp, payload
    REQUIRE(f.payload.size() > 13);
    const auto msg = nlohmann::json::parse(f.payload.substr(13));
    REQUIRE(msg["format"] == "jpeg");
    seen.push_back(centre_of(base64_decode(msg["data"].get<std::string>())));
  }
  for (const Rgb& c : seen) {
    INFO("overlay centre " << c.r << " " << c.g << " " << c.b);
    // Red, the frame the loop took (unlabelled pixels are shown dimmed): never the blue
    // the camera thread wrote into the slot afterwards.
    CHECK(c.r > c.b + 40);
  }
  root->reset();
  ::close(null_fd);
}
