// --replay: a recording as the source of sensor data, in place of the devices and their
// acquisition threads. It fills the same queues the acquisition threads fill live
// (AcquisitionQueues) and gives the loop an index line to tap (index_line()), so the
// loop takes a replayed scan, frame or index edge by the same code as a live one.
//
//   scip_bytes    -> ReplayTransport -> the Hokuyo driver in listen mode -> scans queue
//   camera_frame  -> the V4L2 backend's decoders (YUYV, MJPEG, RGB3)     -> frames queue
//   gpio_event    -> ReplayIndexLine (the loop's IndexTap reads it)
//   annotation    -> the hook given to start() (the simulated world's time origin)
//
// Records are delivered in recorded order when due: at `speed` times the recorded pace
// from the host time of the first delivery, or all at once with speed 0. The pipeline's
// time is the recorded stamps (now_ns()), so the results do not depend on the speed.
// Everything runs on the loop's thread: feed() hands the loop one record at a time (the
// consume callback), so each record reaches the pipeline before the next one is read,
// in the order it was recorded; a record's data never waits behind the next's.
//
// Faults are counted, never dropped silently: the reader's counters (CRC, resyncs, bad
// segments), and records with impossible contents refused by reason (ReplayRefusal) with
// the first segment they were in. At the end one replay.end line gives the totals, one
// replay.segment line each damaged segment, one replay.refused line each reason
// (docs/file-formats.md, "Recordings"). No allocation after start().
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/daemon/acquisition_queues.hpp"
#include "footing/daemon/stream_taps.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/pixel_format/pixel_convert.hpp"
#include "footing/platform/log.hpp"
#include "footing/platform/record.hpp"

namespace footing::daemon {

// Why a replayed record (good CRC) was not given to the pipeline. Counted per reason with
// the first segment it came from, logged at the end of the replay (site replay.refused);
// any of them makes the replay exit 1. docs/file-formats.md, "Recordings".
enum class ReplayRefusal : std::uint8_t {
  camera_header,   // camera_frame payload shorter than its 16-byte header
  camera_size,     // width x height not the configured camera's
  camera_format,   // fourcc not YUYV, MJPG or RGB3
  camera_stride,   // bytes per line impossible for the width (or an odd YUYV width)
  camera_data,     // frame bytes too short for the size, or a JPEG that does not decode
  gpio_size,       // gpio_event payload not 16 bytes
  gpio_content,    // gpio_event with a line role other than 1..3 or rising not 0/1
  unknown_stream,  // a stream id this build does not know
};
inline constexpr std::size_t kReplayRefusalCount = 8;
[[nodiscard]] std::string_view to_string(ReplayRefusal r) noexcept;

struct ReplayCounters {
  std::uint64_t records = 0;                                 // records delivered (good CRC, due)
  std::array<std::uint64_t, 6> by_stream{};                  // index: StreamId 1..5, 0 = other
  std::array<std::uint64_t, kReplayRefusalCount> refused{};  // by ReplayRefusal
  std::array<std::uint64_t, kReplayRefusalCount> refused_first_segment{};  // the first one's
  std::uint64_t frames_refused = 0;  // the camera refusals together (dropped frames, for health)
};

class ReplaySource {
 public:
  // What one step of the replay did.
  enum class Step : std::uint8_t {
    idle,    // nothing due now (or the replay has finished)
    part,    // data is queued; more of the same record follows (a record with several scans)
    record,  // a record was delivered whole: its data (if any) is queued
  };
  // Records delivered per feed() at most: keeps a fast replay's cycle bounded.
  static constexpr std::size_t kMaxRecordsPerFeed = 4096;

  // Opens the recording. A recording that cannot be replayed is refused with its reason
  // logged (site replay.open, replay.segment): no directory (the reader's error), no
  // segment file (invalid_argument), no readable segment (parse_error).
  static Result<std::unique_ptr<ReplaySource>> open(const std::filesystem::path& dir, double speed,
                                                    platform::Logger& log);
  ~ReplaySource();
  ReplaySource(const ReplaySource&) = delete;
  ReplaySource& operator=(const ReplaySource&) = delete;

  // The clock of the recorded stamps: the replay's driver reads it, and so may what
  // should stamp on the recorded time (the simulated CAN wire). Valid from open().
  [[nodiscard]] const Clock& clock() const noexcept { return clock_; }

  // Start-up: logs replay.start, sets up the driver (`laser`: the window laser.* asks
  // for) and the decoders, and from then on fills `queues` (which must outlive this).
  // `on_annotation` gets every annotation record's text, when it is delivered.
  using AnnotationHook = std::function<void(std::string_view text)>;
  Status start(AcquisitionQueues& queues, const hal::hokuyo::HokuyoConfig& laser,
               AnnotationHook on_annotation);

  // The recorded index switch, for the loop's IndexTap. Valid from open().
  [[nodiscard]] hal::GpioInput& index_line() noexcept { return index_line_; }

  // One step at host time now_ns. After every step that is not idle the loop takes what
  // the queues hold, before the next step. No allocation, no exceptions, no blocking.
  Step step(Nanoseconds now_ns) noexcept;

  // One loop cycle's worth of steps: until nothing is due, at most kMaxRecordsPerFeed
  // records. consume(t) after every step that queued data (the loop drains the queues at
  // pipeline time t); delivered(t) after each record was consumed whole.
  template <typename Consume, typename Delivered>
  void feed(Nanoseconds now_ns, Consume&& consume, Delivered&& delivered) {
    for (std::size_t records = 0; records < kMaxRecordsPerFeed;) {
      const Step s = step(now_ns);
      if (s == Step::idle) return;
      consume(now_ns_);
      if (s == Step::record) {
        delivered(now_ns_);
        ++records;
      }
    }
  }

  // The pipeline's time: the stamp of the newest record delivered (0 before the first).
  [[nodiscard]] Nanoseconds now_ns() const noexcept { return now_ns_; }
  // The recording was delivered to its end (and replay.end logged).
  [[nodiscard]] bool finished() const noexcept { return finished_; }
  // --speed 0: the loop should not wait between cycles.
  [[nodiscard]] bool flat_out() const noexcept { return !(speed_ > 0.0); }
  [[nodiscard]] const ReplayCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const platform::RecordReader& reader() const noexcept { return *reader_; }
  // Scans the driver decoded but could not hand on (not the configured window).
  [[nodiscard]] std::uint64_t scans_dropped() const noexcept;
  // Something in the recording was refused: a segment file, a record, a record's content.
  [[nodiscard]] bool damaged() const noexcept;
  // At the end of a finished replay: logs replay.empty (no good record) or replay.damaged
  // and returns false for either (footingd exits 1); true for a whole recording.
  bool report_outcome() noexcept;

 private:
  ReplaySource(std::unique_ptr<platform::RecordReader> reader, std::filesystem::path dir, double speed,
               platform::Logger& log);
  Step dispatch(const platform::Record& record) noexcept;
  Step dispatch_camera_frame(const platform::Record& record) noexcept;
  Step refuse(ReplayRefusal why, const platform::Record& record) noexcept;
  bool queue_next_scan() noexcept;
  void log_end(bool read_error) noexcept;

  std::unique_ptr<platform::RecordReader> reader_;
  std::filesystem::path dir_;
  double speed_ = 1.0;
  platform::Logger& log_;
  SimClock clock_;  // the recorded stamps
  ReplayIndexLine index_line_;
  AcquisitionQueues* queues_ = nullptr;
  AnnotationHook on_annotation_;
  ReplayTransport* transport_ = nullptr;  // owned by scanner_
  std::unique_ptr<hal::hokuyo::HokuyoScanner> scanner_;
  std::unique_ptr<hal::MjpegDecoder> mjpeg_;

  platform::Record record_;
  bool started_ = false;   // the first record was read: the pace is anchored
  bool pending_ = false;   // record_ read but not yet due
  bool draining_ = false;  // the driver may hold more scans of the bytes delivered last
  bool ended_ = false;     // the reader reported the end; the driver is being drained
  bool read_error_ = false;
  bool finished_ = false;
  Nanoseconds first_stamp_ns_ = 0;
  Nanoseconds start_ns_ = 0;
  Nanoseconds now_ns_ = 0;
  ReplayCounters counters_;
};

}  // namespace footing::daemon
