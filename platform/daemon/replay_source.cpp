#include "footing/daemon/replay_source.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <span>
#include <utility>

namespace footing::daemon {

using platform::LogLevel;

std::string_view to_string(ReplayRefusal r) noexcept {
  switch (r) {
    case ReplayRefusal::camera_header: return "camera_header";
    case ReplayRefusal::camera_size: return "camera_size";
    case ReplayRefusal::camera_format: return "camera_format";
    case ReplayRefusal::camera_stride: return "camera_stride";
    case ReplayRefusal::camera_data: return "camera_data";
    case ReplayRefusal::gpio_size: return "gpio_size";
    case ReplayRefusal::gpio_content: return "gpio_content";
    case ReplayRefusal::unknown_stream: return "unknown_stream";
  }
  return "unknown";
}

Result<std::unique_ptr<ReplaySource>> ReplaySource::open(const std::filesystem::path& dir, double speed,
                                                         platform::Logger& log) {
  auto r = platform::RecordReader::open(dir);
  if (!r) {
    FOOTING_LOG(log, LogLevel::error, "replay.open", "cannot open the recording", {"dir", dir.c_str()},
                {"error", to_string(r.error())});
    return fail(r.error());
  }
  if ((*r)->segment_count() == 0) {
    FOOTING_LOG(log, LogLevel::error, "replay.open",
                "no segment file (footing-NNNNNNNNNNNN.frec) in the recording", {"dir", dir.c_str()});
    return fail(Error::invalid_argument);
  }
  if ((*r)->readable_segment_count() == 0) {
    for (const platform::SegmentReport& seg : (*r)->segments()) {
      FOOTING_LOG(log, LogLevel::error, "replay.segment", "segment file skipped whole",
                  {"file", seg.path.c_str()}, {"fault", platform::to_string(seg.fault)},
                  {"bytes", seg.file_bytes}, {"version", seg.version});
    }
    FOOTING_LOG(log, LogLevel::error, "replay.open", "no readable segment in the recording",
                {"dir", dir.c_str()}, {"segments", (*r)->segment_count()});
    return fail(Error::parse_error);
  }
  return std::unique_ptr<ReplaySource>(new ReplaySource(std::move(*r), dir, speed, log));
}

ReplaySource::ReplaySource(std::unique_ptr<platform::RecordReader> reader, std::filesystem::path dir,
                           double speed, platform::Logger& log)
    : reader_(std::move(reader)), dir_(std::move(dir)), speed_(speed), log_(log) {}

ReplaySource::~ReplaySource() = default;

Status ReplaySource::start(AcquisitionQueues& queues, const hal::hokuyo::HokuyoConfig& laser,
                           AnnotationHook on_annotation) {
  FOOTING_LOG(log_, LogLevel::info, "replay.start", "replaying a recording", {"dir", dir_.c_str()},
              {"segments", reader_->segment_count()}, {"bad_segments", reader_->counters().bad_segments},
              {"speed", speed_});
  queues_ = &queues;
  on_annotation_ = std::move(on_annotation);
  // The same driver decodes the recorded bytes, in listen mode (no handshake).
  auto transport = std::make_unique<ReplayTransport>();
  transport_ = transport.get();
  scanner_ = std::make_unique<hal::hokuyo::HokuyoScanner>(std::move(transport), clock_, laser);
  // A UTM-30LX until the recording's PP reply says otherwise.
  if (auto s = scanner_->listen(hal::hokuyo::utm30lx_parameters()); !s) {
    FOOTING_LOG(log_, LogLevel::error, "replay.laser", "the laser window does not fit the sensor",
                {"error", to_string(s.error())});
    return s;
  }
  mjpeg_ = std::make_unique<hal::MjpegDecoder>();
  return ok();
}

ReplaySource::Step ReplaySource::step(Nanoseconds now_ns) noexcept {
  // The scans in the bytes delivered last go first, one per step, before the next record.
  if (draining_) {
    if (queue_next_scan()) return Step::part;
    draining_ = false;
    if (!ended_) return Step::record;
    finished_ = true;
    log_end(read_error_);
    return Step::idle;
  }
  if (finished_ || queues_ == nullptr) return Step::idle;
  if (!pending_) {
    auto more = reader_->next(record_);
    if (!more || !*more) {
      // The end: whatever the driver still holds of the last bytes, then replay.end.
      ended_ = true;
      read_error_ = !more.has_value();
      transport_->finish();
      draining_ = true;
      return step(now_ns);
    }
    pending_ = true;
    if (!started_) {
      started_ = true;
      first_stamp_ns_ = record_.stamp_ns;
      start_ns_ = now_ns;
    }
  }
  const Nanoseconds due = platform::replay_due_ns(first_stamp_ns_, start_ns_, record_.stamp_ns, speed_);
  if (due > now_ns) return Step::idle;
  pending_ = false;
  // Pipeline time follows the recorded stamps, so results do not depend on the speed.
  now_ns_ = std::max(now_ns_, record_.stamp_ns);
  ++counters_.records;
  const auto id = static_cast<std::size_t>(record_.stream);
  ++counters_.by_stream[id < counters_.by_stream.size() ? id : 0];
  return dispatch(record_);
}

ReplaySource::Step ReplaySource::dispatch(const platform::Record& rec) noexcept {
  clock_.set_ns(rec.stamp_ns);  // the driver stamps what it decodes now with the record's time
  switch (rec.stream) {
    case platform::StreamId::scip_bytes:
      (void)transport_->push(rec.payload);  // a full ring is counted (the transport's overflows)
      if (!queue_next_scan()) return Step::record;
      draining_ = true;
      return Step::part;
    case platform::StreamId::camera_frame: return dispatch_camera_frame(rec);
    case platform::StreamId::gpio_event: {
      platform::GpioEventPayload p;
      if (rec.payload.size() != sizeof p) return refuse(ReplayRefusal::gpio_size, rec);
      std::memcpy(&p, rec.payload.data(), sizeof p);
      if (p.line_role < platform::GpioLineRole::tilt_index || p.line_role > platform::GpioLineRole::e_stop ||
          p.rising > 1) {
        return refuse(ReplayRefusal::gpio_content, rec);
      }
      if (p.line_role == platform::GpioLineRole::tilt_index) {
        (void)index_line_.push({p.rising != 0 ? hal::Edge::rising : hal::Edge::falling, p.kernel_stamp_ns});
      }
      return Step::record;
    }
    case platform::StreamId::annotation:
      if (on_annotation_) {
        on_annotation_(
            std::string_view(reinterpret_cast<const char*>(rec.payload.data()), rec.payload.size()));
      }
      return Step::record;
    // Recorded for analysis; the replay drives the pipeline from the streams above.
    case platform::StreamId::tilt_event:
    case platform::StreamId::can_rx: return Step::record;
    default: return refuse(ReplayRefusal::unknown_stream, rec);
  }
}

ReplaySource::Step ReplaySource::dispatch_camera_frame(const platform::Record& rec) noexcept {
  platform::CameraFramePayloadHeader h;
  if (rec.payload.size() < sizeof h) return refuse(ReplayRefusal::camera_header, rec);
  std::memcpy(&h, rec.payload.data(), sizeof h);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(rec.payload.data() + sizeof h);
  const std::span<const std::uint8_t> data(bytes, rec.payload.size() - sizeof h);
  hal::PixelFormat format{};
  if (!hal::pixel_format_of(h.fourcc, format)) return refuse(ReplayRefusal::camera_format, rec);
  CameraFrame& slot = queues_->frames.producer_slot();
  if (h.width != slot.image.width || h.height != slot.image.height)
    return refuse(ReplayRefusal::camera_size, rec);
  const std::size_t stride =
      h.bytes_per_line != 0 ? h.bytes_per_line : hal::packed_stride_bytes(format, static_cast<int>(h.width));
  if (auto s = hal::decode_frame(format, data, stride, *mjpeg_, slot.image); !s) {
    return refuse(
        s.error() == Error::invalid_argument ? ReplayRefusal::camera_stride : ReplayRefusal::camera_data,
        rec);
  }
  slot.image.stamp_ns = rec.stamp_ns;
  slot.image.sequence = h.sequence;
  slot.segmented = false;           // the pipeline segments replayed frames in the loop
  (void)queues_->frames.publish();  // the loop drained the queue after the last record
  return Step::record;
}

ReplaySource::Step ReplaySource::refuse(ReplayRefusal why, const platform::Record& rec) noexcept {
  const auto i = static_cast<std::size_t>(why);
  if (counters_.refused[i]++ == 0) counters_.refused_first_segment[i] = rec.segment;
  if (i <= static_cast<std::size_t>(ReplayRefusal::camera_data)) ++counters_.frames_refused;
  return Step::record;
}

bool ReplaySource::queue_next_scan() noexcept {
  auto r = scanner_->read_scan(queues_->scans.producer_slot(), 0);
  if (!r || !*r) return false;
  (void)queues_->scans.publish();  // the loop drains the queue after every step
  return true;
}

std::uint64_t ReplaySource::scans_dropped() const noexcept {
  return scanner_ ? scanner_->counters().scans_dropped : 0;
}

bool ReplaySource::damaged() const noexcept {
  const auto c = reader_->counters();
  if (c.bad_segments != 0 || c.corrupt != 0 || c.resyncs != 0) return true;
  return std::any_of(counters_.refused.begin(), counters_.refused.end(),
                     [](std::uint64_t n) { return n != 0; });
}

bool ReplaySource::report_outcome() noexcept {
  if (reader_->counters().records == 0) {
    FOOTING_LOG(log_, LogLevel::error, "replay.empty", "no good record in the recording",
                {"dir", dir_.c_str()});
    return false;
  }
  if (damaged()) {
    // The pipeline saw what was good; the exit status says the recording was not whole.
    FOOTING_LOG(log_, LogLevel::error, "replay.damaged",
                "parts of the recording were refused (replay.segment, replay.refused above)",
                {"dir", dir_.c_str()});
    return false;
  }
  return true;
}

// One line with the totals, one per segment that lost anything (with its file), one per
// kind of refused content (with the first segment it was in). Run once, at the end.
void ReplaySource::log_end(bool read_error) noexcept {
  const auto c = reader_->counters();
  FOOTING_LOG(
      log_, LogLevel::info, "replay.end", "end of the recording", {"records", c.records},
      {"corrupt", c.corrupt}, {"crc_mismatch", c.crc_mismatch}, {"oversize", c.oversize},
      {"bad_stamp", c.bad_stamp}, {"truncated", c.truncated}, {"resyncs", c.resyncs},
      {"skipped_bytes", c.skipped_bytes}, {"bad_segments", c.bad_segments}, {"not_regular", c.not_regular},
      {"unreadable", c.unreadable}, {"short_header", c.short_header}, {"bad_magic", c.bad_magic},
      {"bad_version", c.bad_version},
      {"refused", std::accumulate(counters_.refused.begin(), counters_.refused.end(), std::uint64_t{0})},
      {"read_error", read_error});
  for (const platform::SegmentReport& seg : reader_->segments()) {
    if (seg.fault != platform::SegmentFault::none) {
      FOOTING_LOG(log_, LogLevel::error, "replay.segment", "segment file skipped whole",
                  {"file", seg.path.c_str()}, {"fault", platform::to_string(seg.fault)},
                  {"bytes", seg.file_bytes}, {"version", seg.version});
    } else if (seg.damaged() || seg.truncated != 0) {
      FOOTING_LOG(log_, seg.damaged() ? LogLevel::error : LogLevel::warn, "replay.segment",
                  seg.damaged() ? "records refused in segment" : "segment ends inside a record",
                  {"file", seg.path.c_str()}, {"records", seg.records}, {"crc_mismatch", seg.crc_mismatch},
                  {"oversize", seg.oversize}, {"resyncs", seg.resyncs}, {"skipped_bytes", seg.skipped_bytes},
                  {"truncated", seg.truncated});
    }
  }
  for (std::size_t i = 0; i < kReplayRefusalCount; ++i) {
    if (counters_.refused[i] == 0) continue;
    const platform::SegmentReport* seg = reader_->segment(counters_.refused_first_segment[i]);
    FOOTING_LOG(log_, LogLevel::error, "replay.refused", "records with impossible contents not replayed",
                {"reason", to_string(static_cast<ReplayRefusal>(i))}, {"count", counters_.refused[i]},
                {"first_file", seg != nullptr ? seg->path.c_str() : "?"});
  }
}

}  // namespace footing::daemon
