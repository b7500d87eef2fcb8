// The live view's snapshots (what the loop copies into a channel's queue) and their JSON
// encoders and schemas (run on the server's thread). Private to platform/daemon; see
// live_publisher.hpp for the channels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "footing/core/clock.hpp"
#include "footing/live_view/server.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/locomotion_if/transmitter.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/platform/health.hpp"

namespace footing::daemon::live {

struct HealthSample {
  platform::HealthStatus health;
  loco::PerceptionStatus status;  // the last heartbeat
  loco::TerrainZones zones;       // the last TerrainZones
  onboard_core::TerrainPipelineCounters pipeline;
  std::uint64_t cycles = 0, cycle_overruns = 0;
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

// A scan line's points: this header, then `count` records of kPointRecordBytes: x, y, z
// (float32, metres, robot frame) and the terrain class (uint8), packed: the
// foxglove.PointCloud layout sent as is.
struct PointsHeader {
  std::uint32_t count = 0;
  std::uint8_t laser_only = 0;
};
inline constexpr std::size_t kPointRecordBytes = 13;

static_assert(std::is_trivially_copyable_v<HealthSample> && std::is_trivially_copyable_v<CanSample> &&
              std::is_trivially_copyable_v<LogSampleHeader> && std::is_trivially_copyable_v<PointsHeader>);

extern const std::string_view kHealthSchema;      // footing.Health
extern const std::string_view kCanFrameSchema;    // footing.CanFrame

// `server` (may be null) adds its counters to the health message.
live_view::Encoder health_encoder(const live_view::Server* server);
live_view::Encoder can_encoder();
live_view::Encoder log_encoder();
live_view::Encoder points_encoder();

}  // namespace footing::daemon::live
