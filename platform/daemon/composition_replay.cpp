// CompositionRoot, part 3: --replay. Records are delivered in order when due; the
// recorded SCIP bytes go through the Hokuyo driver in listen mode, frames through the
// V4L2 decoders, index edges to the tilt model. See composition_root.hpp.
#include "footing/daemon/composition_root.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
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
        const auto c = replay_->counters();
        FOOTING_LOG(log_, LogLevel::info, "replay.end", "end of the recording", {"records", c.records},
                    {"corrupt", c.corrupt}, {"truncated", c.truncated}, {"resyncs", c.resyncs},
                    {"read_error", !more.has_value()});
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

void CompositionRoot::dispatch_replay(const platform::Record& rec) noexcept {
  replay_clock_.set_ns(rec.stamp_ns);
  switch (rec.stream) {
    case platform::StreamId::scip_bytes:
      (void)replay_transport_->push(rec.payload);
      drain_replay_laser();
      break;
    case platform::StreamId::camera_frame: {
      platform::CameraFramePayloadHeader h;
      if (rec.payload.size() < sizeof h) {
        ++replay_frame_errors_;
        break;
      }
      std::memcpy(&h, rec.payload.data(), sizeof h);
      const auto* bytes = reinterpret_cast<const std::uint8_t*>(rec.payload.data() + sizeof h);
      const std::span<const std::uint8_t> data(bytes, rec.payload.size() - sizeof h);
      hal::PixelFormat format{};
      if (h.width != replay_frame_.width || h.height != replay_frame_.height ||
          !hal::pixel_format_of(h.fourcc, format)) {
        ++replay_frame_errors_;
        break;
      }
      const std::size_t stride = h.bytes_per_line != 0
                                     ? h.bytes_per_line
                                     : hal::packed_stride_bytes(format, static_cast<int>(h.width));
      if (!hal::decode_frame(format, data, stride, *replay_mjpeg_, replay_frame_)) {
        ++replay_frame_errors_;
        break;
      }
      replay_frame_.stamp_ns = rec.stamp_ns;
      replay_frame_.sequence = h.sequence;
      ++counters_.frames_consumed;
      pipeline_->on_image(replay_frame_);
      last_image_ = &replay_frame_;
      break;
    }
    case platform::StreamId::gpio_event: {
      platform::GpioEventPayload p;
      if (rec.payload.size() != sizeof p) break;
      std::memcpy(&p, rec.payload.data(), sizeof p);
      if (p.line_role == 1)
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
    default: break;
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
