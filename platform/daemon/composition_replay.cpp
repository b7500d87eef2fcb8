// CompositionRoot, part 3: --replay. Records are delivered in order when due; the
// recorded SCIP bytes go through the Hokuyo driver in listen mode, frames through the
// V4L2 decoders, index edges to the tilt model. See composition_root.hpp.
#include "footing/daemon/composition_root.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <numeric>
#include <string>
#include <string_view>

#include "composition_detail.hpp"
#include "footing/daemon/can_monitor.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"

namespace footing::daemon {

using platform::LogLevel;
using namespace detail;

void CompositionRoot::deliver_replay(Nanoseconds now_ns) noexcept {
  for (std::size_t n = 0; n < kMaxReplayRecordsPerCycle && !replay_finished_; ++n) {
    if (!replay_pending_) {
      auto more = replay_->next(replay_record_);
      if (!more || !*more) {
        replay_finished_ = true;
        if (replay_transport_ != nullptr) {
          replay_transport_->finish();
          drain_replay_laser();
        }
        log_replay_end(!more.has_value());
        return;
      }
      replay_pending_ = true;
      if (!replay_started_) {
        replay_started_ = true;
        replay_first_stamp_ns_ = replay_record_.stamp_ns;
        replay_start_ns_ = now_ns;
      }
    }
    const Nanoseconds due = platform::replay_due_ns(replay_first_stamp_ns_, replay_start_ns_,
                                                    replay_record_.stamp_ns, replay_speed_);
    if (due > now_ns) return;
    replay_pending_ = false;
    // Pipeline time follows the recorded stamps, so results do not depend on the speed.
    replay_now_ns_ = std::max(replay_now_ns_, replay_record_.stamp_ns);
    ++counters_.replay_records;
    const auto id = static_cast<std::size_t>(replay_record_.stream);
    ++counters_.replay_by_stream[id < counters_.replay_by_stream.size() ? id : 0];
    dispatch_replay(replay_record_);
    if (monitor_) monitor_->poll(replay_now_ns_);
  }
}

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

void CompositionRoot::refuse_replay(ReplayRefusal why, const platform::Record& rec) noexcept {
  const auto i = static_cast<std::size_t>(why);
  if (replay_refused_[i]++ == 0) replay_refused_segment_[i] = rec.segment;
  if (i <= static_cast<std::size_t>(ReplayRefusal::camera_data)) ++replay_frame_errors_;
}

bool CompositionRoot::replay_damaged() const noexcept {
  if (!replay_) return false;
  const auto c = replay_->counters();
  if (c.bad_segments != 0 || c.corrupt != 0 || c.resyncs != 0) return true;
  return std::any_of(replay_refused_.begin(), replay_refused_.end(), [](std::uint64_t n) { return n != 0; });
}

// One line with the totals, one per segment that lost anything (with its file), one per
// kind of refused content (with the first segment it was in). Run once, at the end.
void CompositionRoot::log_replay_end(bool read_error) noexcept {
  const auto c = replay_->counters();
  FOOTING_LOG(log_, LogLevel::info, "replay.end", "end of the recording", {"records", c.records},
              {"corrupt", c.corrupt}, {"crc_mismatch", c.crc_mismatch}, {"oversize", c.oversize}, {"bad_stamp", c.bad_stamp},
              {"truncated", c.truncated}, {"resyncs", c.resyncs}, {"skipped_bytes", c.skipped_bytes},
              {"bad_segments", c.bad_segments}, {"not_regular", c.not_regular}, {"unreadable", c.unreadable},
              {"short_header", c.short_header}, {"bad_magic", c.bad_magic}, {"bad_version", c.bad_version},
              {"refused", std::accumulate(replay_refused_.begin(), replay_refused_.end(), std::uint64_t{0})},
              {"read_error", read_error});
  for (const platform::SegmentReport& seg : replay_->segments()) {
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
    if (replay_refused_[i] == 0) continue;
    const platform::SegmentReport* seg = replay_->segment(replay_refused_segment_[i]);
    FOOTING_LOG(log_, LogLevel::error, "replay.refused", "records with impossible contents not replayed",
                {"reason", to_string(static_cast<ReplayRefusal>(i))}, {"count", replay_refused_[i]},
                {"first_file", seg != nullptr ? seg->path.c_str() : "?"});
  }
}

void CompositionRoot::dispatch_camera_frame(const platform::Record& rec) noexcept {
  platform::CameraFramePayloadHeader h;
  if (rec.payload.size() < sizeof h) return refuse_replay(ReplayRefusal::camera_header, rec);
  std::memcpy(&h, rec.payload.data(), sizeof h);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(rec.payload.data() + sizeof h);
  const std::span<const std::uint8_t> data(bytes, rec.payload.size() - sizeof h);
  hal::PixelFormat format{};
  if (!hal::pixel_format_of(h.fourcc, format)) return refuse_replay(ReplayRefusal::camera_format, rec);
  if (h.width != replay_frame_.width || h.height != replay_frame_.height) {
    return refuse_replay(ReplayRefusal::camera_size, rec);
  }
  const std::size_t stride =
      h.bytes_per_line != 0 ? h.bytes_per_line : hal::packed_stride_bytes(format, static_cast<int>(h.width));
  if (auto s = hal::decode_frame(format, data, stride, *replay_mjpeg_, replay_frame_); !s) {
    return refuse_replay(
        s.error() == Error::invalid_argument ? ReplayRefusal::camera_stride : ReplayRefusal::camera_data,
        rec);
  }
  replay_frame_.stamp_ns = rec.stamp_ns;
  replay_frame_.sequence = h.sequence;
  ++counters_.frames_consumed;
  pipeline_->on_image(replay_frame_);
  last_image_ = &replay_frame_;
}

void CompositionRoot::dispatch_replay(const platform::Record& rec) noexcept {
  replay_clock_.set_ns(rec.stamp_ns);
  switch (rec.stream) {
    case platform::StreamId::scip_bytes:
      (void)replay_transport_->push(rec.payload);
      drain_replay_laser();
      break;
    case platform::StreamId::camera_frame: dispatch_camera_frame(rec); break;
    case platform::StreamId::gpio_event: {
      platform::GpioEventPayload p;
      if (rec.payload.size() != sizeof p) return refuse_replay(ReplayRefusal::gpio_size, rec);
      std::memcpy(&p, rec.payload.data(), sizeof p);
      if (p.line_role < platform::GpioLineRole::tilt_index || p.line_role > platform::GpioLineRole::e_stop ||
          p.rising > 1)
        return refuse_replay(ReplayRefusal::gpio_content, rec);
      if (p.line_role == platform::GpioLineRole::tilt_index)
        on_index_edge({p.rising != 0 ? hal::Edge::rising : hal::Edge::falling, p.kernel_stamp_ns});
      break;
    }
    case platform::StreamId::annotation: {
      const std::string_view text(reinterpret_cast<const char*>(rec.payload.data()), rec.payload.size());
      if (sim_ && text.starts_with(kSimWorldStartNote)) {
        Nanoseconds t0 = 0;
        const auto digits = text.substr(kSimWorldStartNote.size());
        if (std::from_chars(digits.data(), digits.data() + digits.size(), t0).ec == std::errc{}) {
          sim_->set_world_start_ns(t0);
        }
      }
      break;
    }
    // Recorded for analysis; the replay drives the pipeline from the streams above.
    case platform::StreamId::tilt_event:
    case platform::StreamId::can_rx: break;
    default: refuse_replay(ReplayRefusal::unknown_stream, rec); break;
  }
}

void CompositionRoot::drain_replay_laser() noexcept {
  for (;;) {
    auto r = replay_scanner_->read_scan(replay_scan_, 0);
    if (!r || !*r) return;
    process_scan(replay_scan_, replay_now_ns_, /*live=*/false);
  }
}

}  // namespace footing::daemon
