// The live view's snapshots (what the loop copies into a channel's queue) and their
// encoders (run on the server's thread). The messages are platform/foxglove's, the ones
// footing-export writes to MCAP (one copy of each schema and encoder); only the health
// message (footing.Health) is the live view's own. Private to platform/daemon; see
// live_publisher.hpp for the channels.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "footing/core/clock.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/daemon/frame_tree.hpp"
#include "footing/foxglove/messages.hpp"
#include "footing/live_view/server.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/locomotion_if/transmitter.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/platform/health.hpp"

namespace footing::daemon::live {

// footingd's live channels, in the order they are added (channel id = index + 1).
enum class Topic : std::size_t {
  health,
  camera,
  overlay,
  laser_scan,
  points,
  terrain_map,
  transforms,
  log,
  can
};
inline constexpr std::size_t kTopicCount = 9;

// Per channel: samples the loop skipped by the channel's rate (by design, not a loss).
using ThrottledCounts = std::array<std::uint64_t, kTopicCount>;

struct HealthSample {
  platform::HealthStatus health;
  loco::PerceptionStatus status;  // the last heartbeat
  loco::TerrainZones zones;       // the last TerrainZones
  onboard_core::TerrainPipelineCounters pipeline;
  std::uint64_t cycles = 0, cycle_overruns = 0;
  ThrottledCounts throttled{};
};

struct CanSample {
  loco::TxFrame frame;
  std::uint16_t base_id = 0;
  bool sent = false;
};

// A log line: this header, then site_len bytes of the site, then the text.
struct LogSampleHeader {
  std::uint8_t level = 0;  // platform::LogLevel
  std::uint8_t site_len = 0;
};
inline constexpr std::size_t kMaxLogSite = 64;

// A camera image: this header, then width x height x 3 bytes of RGB (rows packed), then
// for the overlay width x height bytes of terrain classes (TerrainClass values).
struct ImageHeader {
  std::int32_t width = 0, height = 0;
  Nanoseconds stamp_ns = 0;
  std::uint64_t sequence = 0;
  std::uint8_t with_labels = 0;
};

// A laser scan: this header, then `count` LaserSteps as the driver made them.
struct ScanHeader {
  Nanoseconds host_stamp_ns = 0;
  std::uint32_t count = 0;
};

// A scan line's labelled points (robot frame at reference_ns): this header, then
// `count` PointRecords.
struct PointsHeader {
  Nanoseconds reference_ns = 0;
  std::uint32_t count = 0;
};
struct PointRecord {
  float x_m = 0, y_m = 0, z_m = 0, intensity = 0;
  TerrainClass terrain{};
};

// The terrain map window: this header, then side x side terrain classes, then side x
// side confidences (percent), row-major.
struct GridHeader {
  MapWindow window;
};

// The /tf tree of one scan (and the camera's fixed mount).
struct TransformsSample {
  std::uint32_t count = 0;
  std::array<foxglove::Transform, kMaxScanTransforms + 1> transforms{};
};

static_assert(std::is_trivially_copyable_v<HealthSample> && std::is_trivially_copyable_v<CanSample> &&
              std::is_trivially_copyable_v<LogSampleHeader> && std::is_trivially_copyable_v<ImageHeader> &&
              std::is_trivially_copyable_v<ScanHeader> && std::is_trivially_copyable_v<LaserStep> &&
              std::is_trivially_copyable_v<PointsHeader> && std::is_trivially_copyable_v<PointRecord> &&
              std::is_trivially_copyable_v<GridHeader> && std::is_trivially_copyable_v<TransformsSample>);

extern const std::string_view kHealthSchema;  // footing.Health

// `server` (may be null) adds its counters (and each channel's) to the health message.
live_view::Encoder health_encoder(const live_view::Server* server);
live_view::Encoder can_encoder();
live_view::Encoder log_encoder();
live_view::Encoder image_encoder(int jpeg_quality);  // camera and overlay (tinted by its labels)
live_view::Encoder laser_scan_encoder();
live_view::Encoder points_encoder();
live_view::Encoder grid_encoder();
live_view::Encoder transforms_encoder();

// The topic's name as the health message and the summary line call it.
std::string_view topic_key(Topic t) noexcept;

}  // namespace footing::daemon::live
