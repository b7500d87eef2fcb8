// footing-export's observer: what the replayed loop makes (loop_observer.hpp), encoded
// as Foxglove messages (platform/foxglove) and written to an MCAP file. One channel
// per Footing stream (footing::foxglove::Channel); the map and the overlay are
// throttled to a period of recorded time, everything else is written as it comes.
// Runs on the loop's thread of a replay, so it may allocate and write files.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "footing/daemon/composition_root.hpp"
#include "footing/daemon/loop_observer.hpp"
#include "footing/foxglove/jpeg_encoder.hpp"
#include "footing/foxglove/mcap_writer.hpp"
#include "footing/foxglove/messages.hpp"
#include "footing/foxglove/schemas.hpp"

namespace footing::exporter {

struct ExportOptions {
  Nanoseconds map_period_ns = 1 * kNsPerS;      // one terrain map a second of recorded time
  Nanoseconds overlay_period_ns = kNsPerS / 2;  // one labelled overlay every 0.5 s
  int jpeg_quality = 85;
};

// What could not be written, by reason (the tool prints every non-zero one).
struct ExportCounters {
  std::array<std::uint64_t, foxglove::kChannelCount> messages{};  // written, by channel
  std::uint64_t jpeg_failures = 0;                                // an image libturbojpeg refused
  std::uint64_t write_refused = 0;         // the MCAP writer refused a message (see its counters)
  std::uint64_t can_undecoded = 0;         // a contract frame that did not decode (written anyway)
  std::uint64_t can_not_sent = 0;          // frames the (simulated) bus refused (written anyway)
  std::uint64_t scans_without_points = 0;  // no labelled points (scan not placed): no cloud, no laser pose
  std::uint64_t steps_without_range = 0;   // laser steps with an error code (range 0 in the scan)
  std::uint64_t log_lines_unparsed = 0;    // a log line without level= or site= (written as UNKNOWN)
};

// footingd's log lines, caught in an anonymous memory file (the logger's write never
// blocks, as it could on a pipe) and read back as whole lines.
class LogCapture {
 public:
  LogCapture();
  ~LogCapture();
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;
  [[nodiscard]] int fd() const noexcept { return fd_; }  // -1: memfd_create failed
  // Calls on_line(line) for every whole line written since the last call.
  template <typename Line>
  void drain(Line&& on_line) {
    read_new();
    std::size_t start = 0;
    for (std::size_t nl; (nl = pending_.find('\n', start)) != std::string::npos; start = nl + 1) {
      on_line(std::string_view(pending_).substr(start, nl - start));
    }
    pending_.erase(0, start);
  }

 private:
  void read_new();
  int fd_ = -1;
  std::size_t read_ = 0;
  std::string pending_;
};

class McapExport final : public daemon::LoopObserver {
 public:
  // Declares the channels on `writer`. The root must be built (its pipeline exists).
  static Result<std::unique_ptr<McapExport>> create(foxglove::McapWriter& writer,
                                                    const daemon::CompositionRoot& root,
                                                    ExportOptions options);

  void on_scan(const LaserScan& scan, const onboard_core::LineResult& line, Nanoseconds t) noexcept override;
  void on_image(const ImageRgb8& image, Nanoseconds t) noexcept override;
  void on_can_frame(const loco::TxFrame& frame, bool sent) noexcept override;
  // One logfmt line footingd's logger wrote (without its newline), stamped t.
  void on_log_line(std::string_view line, Nanoseconds t) noexcept;
  // Log lines are read from `capture` before each event, so a line is stamped with the
  // replay's time when it was written (null: only on_log_line()).
  void capture_log(LogCapture* capture) noexcept { capture_ = capture; }
  // The transforms that do not move (base_link -> camera), once at the start.
  void write_static_transforms(Nanoseconds t) noexcept;

  [[nodiscard]] const ExportCounters& counters() const noexcept { return counters_; }

 private:
  McapExport(foxglove::McapWriter& writer, const daemon::CompositionRoot& root, ExportOptions options)
      : writer_(writer), root_(root), options_(options), jpeg_(options.jpeg_quality) {}
  void put(foxglove::Channel c, Nanoseconds t) noexcept;  // writes json_ on channel c
  void write_map(Nanoseconds t) noexcept;
  void write_overlay(Nanoseconds t) noexcept;
  void drain_log() noexcept;

  foxglove::McapWriter& writer_;
  const daemon::CompositionRoot& root_;
  ExportOptions options_;
  foxglove::JpegEncoder jpeg_;
  std::array<std::uint16_t, foxglove::kChannelCount> ids_{};
  std::string json_;
  std::vector<std::byte> scratch_;
  std::vector<TerrainClass> cells_;
  std::vector<std::uint8_t> confidence_;
  Nanoseconds next_map_ns_ = 0, next_overlay_ns_ = 0;
  LogCapture* capture_ = nullptr;
  ExportCounters counters_;
};

}  // namespace footing::exporter
