// footingd's live channels (platform/daemon/live_encoders.*): each snapshot the loop
// queues becomes, on the server's thread, exactly the message footing-export writes for
// the same data (platform/foxglove's encoder: one copy), a damaged snapshot is refused
// (the server counts it as an encode error), and the rate gate lets one sample through
// per period and counts the rest.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "footing/daemon/live_publisher.hpp"
#include "footing/foxglove/messages.hpp"
#include "footing/foxglove/schemas.hpp"
#include "footing/locomotion_if/codec.hpp"
#include "live_encoders.hpp"

using namespace footing;
using namespace footing::daemon;
namespace fg = footing::foxglove;
using nlohmann::json;

namespace {

template <typename H>
std::vector<std::byte> snapshot(const H& header, const void* body = nullptr, std::size_t body_bytes = 0) {
  const auto head = std::as_bytes(std::span<const H>(&header, 1));
  std::vector<std::byte> out(head.begin(), head.end());
  const auto* b = static_cast<const std::byte*>(body);
  if (b != nullptr) out.insert(out.end(), b, b + body_bytes);
  return out;
}

std::string run(const live_view::Encoder& e, std::span<const std::byte> raw, Nanoseconds t = 0) {
  std::string out = "stale";  // the encoder replaces, never appends
  REQUIRE(e(t, raw, out));
  return out;
}

bool refuses(const live_view::Encoder& e, std::span<const std::byte> raw) {
  std::string out;
  return !e(0, raw, out);
}

}  // namespace

TEST_CASE("the rate gate lets one sample through per period and counts the rest") {
  RateGate g(100 * kNsPerMs);
  CHECK(g.due(5 * kNsPerS));  // the first is always due
  CHECK_FALSE(g.due(5 * kNsPerS + 50 * kNsPerMs));
  CHECK_FALSE(g.due(5 * kNsPerS + 99 * kNsPerMs));
  CHECK(g.due(5 * kNsPerS + 100 * kNsPerMs));
  CHECK(g.throttled() == 2);
}

TEST_CASE("the live laser scan is footing-export's foxglove.LaserScan of the same scan") {
  LaserScan scan;
  scan.host_stamp_ns = 7 * kNsPerS + 123;
  for (int i = 0; i < 5; ++i) {
    LaserStep s;
    s.angle_rad = -0.5F + 0.25F * static_cast<float>(i);
    s.range_m = 1.0F + static_cast<float>(i);
    s.intensity = 100.0F * static_cast<float>(i);
    s.step = static_cast<std::uint16_t>(i);
    s.error_code = i == 2 ? 7 : 0;
    scan.steps.push_back(s);
  }
  live::ScanHeader h{scan.host_stamp_ns, 5};
  const auto raw = snapshot(h, scan.steps.data(), 5 * sizeof(LaserStep));
  std::string want;
  (void)fg::encode_laser_scan(want, scan, fg::kLaserFrame);
  CHECK(run(live::laser_scan_encoder(), raw) == want);
  CHECK(refuses(live::laser_scan_encoder(), std::span(raw).first(raw.size() - 1)));
}

TEST_CASE("the live points are footing-export's foxglove.PointCloud of the same line") {
  PointCloud pc;
  pc.x_m = {1.0F, 2.0F};
  pc.y_m = {0.5F, -0.5F};
  pc.z_m = {0.0F, 0.1F};
  pc.intensity = {1500.0F, 3000.0F};
  const std::vector<TerrainClass> labels{TerrainClass::grass, TerrainClass::metal};
  const live::PointRecord recs[] = {{1.0F, 0.5F, 0.0F, 1500.0F, TerrainClass::grass},
                                    {2.0F, -0.5F, 0.1F, 3000.0F, TerrainClass::metal}};
  const auto raw = snapshot(live::PointsHeader{3 * kNsPerS, 2}, recs, sizeof recs);
  std::string want;
  std::vector<std::byte> scratch;
  fg::encode_point_cloud(want, 3 * kNsPerS, fg::kRobotFrame, pc, labels, scratch);
  CHECK(run(live::points_encoder(), raw) == want);
  CHECK(refuses(live::points_encoder(), std::span(raw).first(raw.size() - 1)));
}

TEST_CASE("the live terrain map is footing-export's foxglove.Grid of the same window") {
  live::GridHeader h{
      {.stamp_ns = 9 * kNsPerS, .origin_x_m = -1.0, .origin_y_m = 2.0, .cell_m = 0.05, .side = 2}};
  const std::vector<TerrainClass> terrain{TerrainClass::unknown, TerrainClass::sand, TerrainClass::concrete,
                                          TerrainClass::grass};
  const std::vector<std::uint8_t> conf{0, 40, 80, 100};
  std::vector<std::byte> body(8);
  std::memcpy(body.data(), terrain.data(), 4);
  std::memcpy(body.data() + 4, conf.data(), 4);
  const auto raw = snapshot(h, body.data(), body.size());
  std::string want;
  std::vector<std::byte> scratch;
  fg::encode_grid(want, fg::kOdomFrame,
                  {.stamp_ns = 9 * kNsPerS,
                   .origin_x_m = -1.0,
                   .origin_y_m = 2.0,
                   .cell_m = 0.05,
                   .columns = 2,
                   .rows = 2,
                   .terrain = terrain,
                   .confidence_pct = conf},
                  scratch);
  CHECK(run(live::grid_encoder(), raw) == want);
  CHECK(refuses(live::grid_encoder(), std::span(raw).first(raw.size() - 1)));
}

TEST_CASE("the live transforms are footing-export's foxglove.FrameTransforms") {
  live::TransformsSample s;
  s.count = 2;
  s.transforms[0] = {kNsPerS, fg::kOdomFrame, fg::kRobotFrame, 1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  s.transforms[1] = {kNsPerS, fg::kRobotFrame, fg::kCameraFrame, 0.1, 0.0, 0.3, 0.5, -0.5, 0.5, -0.5};
  std::string want;
  fg::encode_frame_transforms(want, std::span<const fg::Transform>(s.transforms.data(), 2));
  CHECK(run(live::transforms_encoder(), snapshot(s)) == want);
  s.count = 99;  // more than the sample holds
  CHECK(refuses(live::transforms_encoder(), snapshot(s)));
}

TEST_CASE("the live CAN frame and log line are footing-export's footing.CanFrame and foxglove.Log") {
  loco::PerceptionStatus st{};
  live::CanSample c;
  c.base_id = loco::kDefaultBaseId;
  c.frame.id = loco::kDefaultBaseId + 2;
  c.frame.len = static_cast<std::uint8_t>(loco::kFrameLen);
  (void)loco::encode(st, 3, c.frame.data);
  c.sent = false;
  std::string want;
  CHECK(fg::encode_can_frame(want, 5 * kNsPerS, c.frame.id,
                             std::span<const std::uint8_t>(c.frame.data, c.frame.len), c.base_id, false));
  const std::string got = run(live::can_encoder(), snapshot(c), 5 * kNsPerS);
  CHECK(got == want);
  CHECK(json::parse(got)["sent"] == false);
  CHECK(json::parse(got)["decode"] == "ok");

  const std::string site = "daemon.ready", text = "msg=\"ready\" cycles=0";
  live::LogSampleHeader lh{static_cast<std::uint8_t>(platform::LogLevel::warn),
                           static_cast<std::uint8_t>(site.size())};
  const std::string body = site + text;
  const auto raw = snapshot(lh, body.data(), body.size());
  std::string log_want;
  fg::encode_log(log_want, 4 * kNsPerS, fg::LogLevel::warning, text, site);
  CHECK(run(live::log_encoder(), raw, 4 * kNsPerS) == log_want);
}

TEST_CASE("the live camera image is a JPEG foxglove.CompressedImage; the overlay is tinted by its labels") {
  constexpr int kW = 16, kH = 8;
  constexpr std::size_t kPixels = kW * kH;
  std::vector<std::byte> body(kPixels * 4, std::byte{128});
  for (std::size_t i = 0; i < kPixels; ++i)
    body[kPixels * 3 + i] = static_cast<std::byte>(TerrainClass::grass);
  live::ImageHeader h{kW, kH, 2 * kNsPerS, 41, 0};
  const auto camera = snapshot(h, body.data(), kPixels * 3);
  h.with_labels = 1;
  const auto overlay = snapshot(h, body.data(), kPixels * 4);
  const live_view::Encoder e = live::image_encoder(85);
  const json cam = json::parse(run(e, camera));
  CHECK(cam["format"] == "jpeg");
  CHECK(cam["frame_id"] == std::string(fg::kCameraFrame));
  CHECK(cam["timestamp"]["sec"] == 2);
  CHECK(cam["data"].get<std::string>().starts_with("/9j/"));  // base64 of the JPEG SOI marker
  const json over = json::parse(run(e, overlay));
  CHECK(over["data"] != cam["data"]);  // the labels' colour over the grey
  CHECK(refuses(e, std::span(overlay).first(overlay.size() - 1)));
  h.width = 0;
  CHECK(refuses(e, snapshot(h)));
}
