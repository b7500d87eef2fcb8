// Writes an MCAP file with every Footing channel (platform/foxglove's encoders on
// synthetic data: a gradient image, a scan with error steps, a labelled cloud, a map
// window, transforms, log lines, CAN frames of the contract and one not ours), in small
// chunks so the file has many. The ctest foxglove_mcap_js reads it with @mcap/core.
//   foxglove_write_sample OUT.mcap
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "footing/foxglove/jpeg_encoder.hpp"
#include "footing/foxglove/mcap_writer.hpp"
#include "footing/foxglove/messages.hpp"
#include "footing/foxglove/schemas.hpp"
#include "footing/locomotion_if/codec.hpp"

namespace fg = footing::foxglove;
using footing::Nanoseconds;
using footing::TerrainClass;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: foxglove_write_sample OUT.mcap\n");
    return 2;
  }
  auto sink = fg::FileSink::create(argv[1]);
  if (!sink) {
    std::fprintf(stderr, "%s: cannot create\n", argv[1]);
    return 1;
  }
  auto w =
      fg::McapWriter::start(**sink, {.chunk_bytes = 16 * 1024, .profile = "", .library = "footing-sample"});
  if (!w) return 1;
  std::vector<std::uint16_t> id(fg::kChannelCount);
  for (std::size_t i = 0; i < fg::kChannelCount; ++i) {
    auto c = (*w)->add_channel(fg::channel_spec(static_cast<fg::Channel>(i)));
    if (!c) return 1;
    id[i] = *c;
  }
  auto ch = [&](fg::Channel c) { return id[static_cast<std::size_t>(c)]; };
  std::string json;
  std::vector<std::byte> scratch;
  fg::JpegEncoder jpeg;
  footing::ImageRgb8 img;
  img.resize(64, 48);
  bool ok = true;
  for (int k = 0; k < 20; ++k) {
    const Nanoseconds t = 1'000'000'000 + k * 50'000'000LL;
    for (std::size_t i = 0; i < img.data.size(); ++i)
      img.data[i] = static_cast<std::uint8_t>((i + static_cast<std::size_t>(k) * 9) % 251);
    img.stamp_ns = t;
    auto j = jpeg.encode(img);
    if (!j) return 1;
    json.clear();
    fg::encode_compressed_image(json, t, fg::kCameraFrame, *j, "jpeg");
    ok &= (*w)->write(ch(fg::Channel::camera), t, json).has_value();
    ok &= (*w)->write(ch(fg::Channel::overlay), t, json).has_value();

    footing::LaserScan scan;
    scan.host_stamp_ns = t;
    for (int s = 0; s < 181; ++s) {
      const bool err = s % 17 == 0;
      scan.steps.push_back({static_cast<float>((s - 90) * M_PI / 180.0),
                            err ? NAN : 1.0F + 0.01F * static_cast<float>(s), err ? NAN : 1000.0F,
                            static_cast<std::uint16_t>(s), static_cast<std::uint16_t>(err ? 1 : 0)});
    }
    json.clear();
    fg::encode_laser_scan(json, scan, fg::kLaserFrame);
    ok &= (*w)->write(ch(fg::Channel::laser_scan), t, json).has_value();

    footing::PointCloud cloud;
    cloud.reserve(100);
    std::vector<TerrainClass> labels;
    for (int p = 0; p < 100; ++p) {
      (void)cloud.push_back({0.5F + 0.01F * static_cast<float>(p), 0.0F, -0.3F, 800.0F, 1.0F, t, 0, 0, 0.1F});
      labels.push_back(static_cast<TerrainClass>(p % 5));
    }
    json.clear();
    fg::encode_point_cloud(json, t, fg::kRobotFrame, cloud, labels, scratch);
    ok &= (*w)->write(ch(fg::Channel::points), t, json).has_value();

    const fg::Transform tf[] = {{t, fg::kOdomFrame, fg::kRobotFrame, 0.01 * k, 0, 0, 0, 0, 0, 1},
                                {t, fg::kRobotFrame, fg::kLaserFrame, 0.2, 0, 0.3, 0, 0.1, 0, 0.995}};
    json.clear();
    fg::encode_frame_transforms(json, tf);
    ok &= (*w)->write(ch(fg::Channel::transforms), t, json).has_value();

    std::vector<TerrainClass> cells(32 * 16);
    std::vector<std::uint8_t> conf(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      cells[c] = static_cast<TerrainClass>((c / 7 + static_cast<std::size_t>(k)) % 5);
      conf[c] = static_cast<std::uint8_t>(c % 101);
    }
    json.clear();
    fg::encode_grid(json, fg::kOdomFrame,
                    {.stamp_ns = t,
                     .origin_x_m = -0.8,
                     .origin_y_m = -0.4,
                     .cell_m = 0.05,
                     .columns = 32,
                     .rows = 16,
                     .terrain = cells,
                     .confidence_pct = conf},
                    scratch);
    ok &= (*w)->write(ch(fg::Channel::terrain_map), t, json).has_value();

    json.clear();
    fg::encode_log(json, t, k % 3 == 0 ? fg::LogLevel::warning : fg::LogLevel::info,
                   "level=info site=sample msg=\"line " + std::to_string(k) + "\"", "sample");
    ok &= (*w)->write(ch(fg::Channel::log), t, json).has_value();

    footing::loco::TerrainZones z{};
    z.zone[0][0] = {footing::loco::TerrainClass::grass, 80};
    std::uint8_t frame[8];
    (void)footing::loco::encode(z, static_cast<std::uint8_t>(k & 15), frame);
    json.clear();
    (void)fg::encode_can_frame(json, t, 0x120, frame, 0x120);
    ok &= (*w)->write(ch(fg::Channel::can), t, json).has_value();
    json.clear();
    (void)fg::encode_can_frame(json, t, 0x300, frame, 0x120);
    ok &= (*w)->write(ch(fg::Channel::can), t, json).has_value();
  }
  if (!ok || !(*w)->finish() || !(*sink)->close()) {
    std::fprintf(stderr, "%s: write failed\n", argv[1]);
    return 1;
  }
  std::printf("%s: %llu messages, %llu chunks\n", argv[1],
              static_cast<unsigned long long>((*w)->counters().messages),
              static_cast<unsigned long long>((*w)->counters().chunks));
  return 0;
}
