// The Foxglove JSON encoders: the JSON itself (escaping, numbers, base64), and each
// message's fields as Foxglove's schemas name them. tests/js/mcap validates the same
// messages against @foxglove/schemas' JSON schemas; these pin the values.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "footing/core/terrain_palette.hpp"
#include "footing/foxglove/jpeg_encoder.hpp"
#include "footing/foxglove/json_out.hpp"
#include "footing/foxglove/messages.hpp"
#include "footing/foxglove/schemas.hpp"
#include "footing/locomotion_if/codec.hpp"

namespace fg = footing::foxglove;
using footing::TerrainClass;

namespace {
std::string b64(std::string_view s) {
  std::string out;
  fg::append_base64(out, std::as_bytes(std::span<const char>(s.data(), s.size())));
  return out;
}
bool has(const std::string& s, std::string_view part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST_CASE("base64 follows RFC 4648's test vectors") {
  CHECK(b64("").empty());
  CHECK(b64("f") == "Zg==");
  CHECK(b64("fo") == "Zm8=");
  CHECK(b64("foo") == "Zm9v");
  CHECK(b64("foob") == "Zm9vYg==");
  CHECK(b64("fooba") == "Zm9vYmE=");
  CHECK(b64("foobar") == "Zm9vYmFy");
}

TEST_CASE("JSON: commas, escapes, stamps, and non-finite numbers written as 0 and counted") {
  std::string out;
  fg::JsonOut j(out);
  j.begin_object();
  j.key("s").string("a\"b\\c\n\x01");
  j.key("n").number(0.25);
  j.key("nan").number(std::numeric_limits<double>::quiet_NaN());
  j.key("t").time(3'000'000'007);
  j.key("a").begin_array().integer(-1).unsigned_integer(2).boolean(true).end_array();
  j.end_object();
  CHECK(out == R"({"s":"a\"b\\c\u000a\u0001","n":0.25,"nan":0,"t":{"sec":3,"nsec":7},"a":[-1,2,true]})");
  CHECK(j.non_finite() == 1);
}

TEST_CASE("every channel names a Foxglove schema, JSON-encoded") {
  for (std::size_t i = 0; i < fg::kChannelCount; ++i) {
    const auto& c = fg::channel_spec(static_cast<fg::Channel>(i));
    CHECK(c.topic.starts_with("/"));
    CHECK(c.message_encoding == "json");
    CHECK(c.schema.encoding == "jsonschema");
    CHECK(c.schema.data.starts_with("{\"title\":\"" + std::string(c.schema.name) + "\""));
  }
  CHECK(fg::channel_spec(fg::Channel::laser_scan).schema.name == "foxglove.LaserScan");
  CHECK(fg::channel_spec(fg::Channel::points).schema.name == "foxglove.PointCloud");
  CHECK(fg::channel_spec(fg::Channel::terrain_map).schema.name == "foxglove.Grid");
}

TEST_CASE("a laser scan: angles of the first and last step, error steps as range 0") {
  footing::LaserScan scan;
  scan.host_stamp_ns = 1'500'000'000;
  scan.steps = {
      {-0.5F, 1.25F, 100.0F, 0, 0},
      {0.0F, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN(), 1, 4},
      {0.5F, 2.0F, 300.0F, 2, 0}};
  std::string out;
  CHECK(fg::encode_laser_scan(out, scan, "laser") == 1);
  CHECK(has(out, R"("timestamp":{"sec":1,"nsec":500000000})"));
  CHECK(has(out, R"("start_angle":-0.5,"end_angle":0.5)"));
  CHECK(has(out, R"("ranges":[1.25,0,2])"));
  CHECK(has(out, R"("intensities":[100,0,300])"));
  CHECK(has(out, R"("frame_id":"laser")"));
}

TEST_CASE("a labelled cloud packs 20 bytes a point with class and palette colour") {
  footing::PointCloud cloud;
  cloud.reserve(2);
  REQUIRE(cloud.push_back({1.0F, 2.0F, 3.0F, 50.0F, 4.0F, 0, 0, 0, 0.0F}));
  REQUIRE(cloud.push_back({-1.0F, 0.5F, 0.0F, 10.0F, 1.0F, 0, 0, 1, 0.0F}));
  const TerrainClass labels[] = {TerrainClass::sand, TerrainClass::metal};
  std::string out;
  std::vector<std::byte> scratch;
  fg::encode_point_cloud(out, 10, "base_link", cloud, labels, scratch);
  REQUIRE(scratch.size() == 40);
  float x = 0.0F;
  std::memcpy(&x, scratch.data() + 20, 4);
  CHECK(x == -1.0F);
  CHECK(std::to_integer<int>(scratch[16]) == 2);  // sand
  CHECK(std::to_integer<int>(scratch[36]) == 4);  // metal
  CHECK(std::to_integer<int>(scratch[37]) == footing::terrain_colour(TerrainClass::metal).r);
  CHECK(has(out, R"("point_stride":20)"));
  CHECK(has(out, R"({"name":"class","offset":16,"type":1})"));
  std::string data;
  fg::append_base64(data, scratch);
  CHECK(has(out, "\"data\":\"" + data + "\""));
}

TEST_CASE("a grid window: 6 bytes a cell, unknown cells transparent") {
  const TerrainClass terrain[] = {TerrainClass::unknown, TerrainClass::grass, TerrainClass::concrete,
                                  TerrainClass::unknown, TerrainClass::sand,  TerrainClass::grass};
  const std::uint8_t conf[] = {0, 80, 90, 0, 55, 100};
  fg::GridWindow g{.stamp_ns = 0,
                   .origin_x_m = -1.0,
                   .origin_y_m = 2.0,
                   .cell_m = 0.1,
                   .columns = 3,
                   .rows = 2,
                   .terrain = terrain,
                   .confidence_pct = conf};
  std::string out;
  std::vector<std::byte> scratch;
  fg::encode_grid(out, "odom", g, scratch);
  REQUIRE(scratch.size() == 36);
  CHECK(std::to_integer<int>(scratch[5]) == 0);  // unknown: alpha 0
  CHECK(std::to_integer<int>(scratch[6]) == 1);  // grass
  CHECK(std::to_integer<int>(scratch[7]) == 80);
  CHECK(std::to_integer<int>(scratch[11]) == 255);  // alpha
  CHECK(has(out, R"("column_count":3,"cell_size":{"x":0.1,"y":0.1},"row_stride":18,"cell_stride":6)"));
  CHECK(has(out, R"("position":{"x":-1,"y":2,"z":0})"));
}

TEST_CASE("transforms and log lines") {
  const fg::Transform t[] = {{5, "odom", "base_link", 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}};
  std::string out;
  fg::encode_frame_transforms(out, t);
  CHECK(
      out ==
      R"({"transforms":[{"timestamp":{"sec":0,"nsec":5},"parent_frame_id":"odom","child_frame_id":"base_link",)"
      R"("translation":{"x":1,"y":0,"z":0},"rotation":{"x":0,"y":0,"z":0,"w":1}}]})");
  out.clear();
  fg::encode_log(out, 0, fg::LogLevel::warning, "laser.lost \"x\"", "footingd");
  CHECK(
      out ==
      R"({"timestamp":{"sec":0,"nsec":0},"level":3,"message":"laser.lost \"x\"","name":"footingd","file":"","line":0})");
}

TEST_CASE("CAN frames of the contract are decoded; others and bad ones are said to be") {
  footing::loco::PerceptionStatus st;
  st.state = footing::loco::PerceptionState::degraded;
  st.camera = footing::loco::Health::fault;
  st.processing_latency_ms = 12;
  std::uint8_t frame[8];
  REQUIRE(footing::loco::encode(st, 3, frame));
  std::string out;
  CHECK(fg::encode_can_frame(out, 1, 0x122, frame, 0x120));
  CHECK(has(out, R"("message":"PerceptionStatus","decode":"ok","counter":3)"));
  CHECK(has(out, R"("perception_state":"degraded")"));
  CHECK(has(out, R"("camera_health":"fault")"));
  CHECK(has(out, R"("processing_latency_ms":12)"));

  frame[0] ^= 0xFF;  // E2E CRC broken
  out.clear();
  CHECK_FALSE(fg::encode_can_frame(out, 1, 0x122, frame, 0x120));
  CHECK(has(out, R"("decode":"bad_crc")"));
  CHECK(has(out, R"("signals":{})"));

  out.clear();
  CHECK(fg::encode_can_frame(out, 1, 0x300, frame, 0x120));
  CHECK(has(out, R"("message":"unknown","decode":"not_ours")"));
}

TEST_CASE("the shape and hazard messages are decoded, unknown values as null") {
  namespace loco = footing::loco;
  loco::TerrainShape shape;
  shape.band = loco::Band::mid;
  shape.at(loco::Side::left) = {loco::Negotiability::rough, 120, 0, 4};
  shape.at(loco::Side::right) = {};  // nothing known
  std::uint8_t frame[8];
  REQUIRE(loco::encode(shape, 5, frame));
  std::string out;
  CHECK(fg::encode_can_frame(out, 1, 0x124, frame, 0x120));  // base + 4: TerrainShapeMid
  CHECK(has(out, R"("message":"TerrainShapeMid","decode":"ok","counter":5)"));
  CHECK(has(
      out, R"("left_negotiability":"rough","left_step_up_mm":120,"left_step_down_mm":0,"left_slope_deg":4)"));
  CHECK(has(
      out,
      R"("right_negotiability":"unknown","right_step_up_mm":null,"right_step_down_mm":null,"right_slope_deg":null)"));

  out.clear();  // the same bytes under the near id fail the E2E check (the band is in the data id)
  CHECK_FALSE(fg::encode_can_frame(out, 1, 0x123, frame, 0x120));
  CHECK(has(out, R"("signals":{})"));

  loco::TerrainHazard hazard;
  hazard.kind = loco::HazardKind::gap;
  hazard.distance_mm = 1250;
  hazard.search_range_mm = 2500;
  hazard.height_mm = loco::kStepUnknown_mm;
  REQUIRE(loco::encode(hazard, 1, frame));
  out.clear();
  CHECK(fg::encode_can_frame(out, 1, 0x126, frame, 0x120));
  CHECK(
      has(out,
          R"("hazard_kind":"gap","hazard_distance_mm":1250,"search_range_mm":2500,"hazard_height_mm":null)"));
}

TEST_CASE("the JPEG encoder writes a JPEG and refuses an image without its bytes") {
  footing::ImageRgb8 img;
  img.resize(32, 16);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 7);
  fg::JpegEncoder enc(80);
  auto jpeg = enc.encode(img);
  REQUIRE(jpeg);
  REQUIRE(jpeg->size() > 100);
  CHECK(std::to_integer<int>((*jpeg)[0]) == 0xFF);
  CHECK(std::to_integer<int>((*jpeg)[1]) == 0xD8);
  CHECK(std::to_integer<int>((*jpeg)[jpeg->size() - 1]) == 0xD9);
  img.data.resize(10);
  CHECK(enc.encode(img).error() == footing::Error::invalid_argument);
}
