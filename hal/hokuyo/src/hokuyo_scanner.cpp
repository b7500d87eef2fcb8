#include "footing/hal/hokuyo/hokuyo_scanner.hpp"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace footing::hal::hokuyo {
namespace {

constexpr Nanoseconds kFlushTimeoutNs = 300 * kNsPerMs;

// Does the echo answer `cmd`? Exactly, or for scan commands: same command and window
// (a sensor echoes the remaining-scan count, which differs from what we asked for).
bool echo_matches(std::string_view echo, std::string_view cmd) noexcept {
  if (echo == cmd) return true;
  ScipScanCommand a{}, b{};
  if (!parse_scan_command(echo, a) || !parse_scan_command(cmd, b)) return false;
  return a.cmd[0] == b.cmd[0] && a.cmd[1] == b.cmd[1] && a.start_step == b.start_step &&
         a.end_step == b.end_step && a.cluster == b.cluster;
}

void sleep_bounded(Nanoseconds ns) {
  if (ns <= 0) return;
  ::poll(nullptr, 0, static_cast<int>(std::min<Nanoseconds>((ns + kNsPerMs - 1) / kNsPerMs, 60'000)));
}

}  // namespace

HokuyoScanner::HokuyoScanner(std::unique_ptr<ByteTransport> transport, const Clock& clock,
                             HokuyoConfig config)
    : transport_(std::move(transport)), clock_(clock), config_(config), parser_(config.max_steps) {
  config_.cluster = std::clamp<std::uint16_t>(config_.cluster, 1, 99);
  backoff_ns_ = config_.backoff_initial_ns;
}

Error HokuyoScanner::error_for(ScipStatusClass cls) noexcept {
  switch (cls) {
    case ScipStatusClass::undefined_command: return Error::unsupported;
    case ScipStatusClass::parameter_error: return Error::invalid_argument;
    case ScipStatusClass::denied:
    case ScipStatusClass::abnormal:
    case ScipStatusClass::other: return Error::device_error;
    case ScipStatusClass::ok:
    case ScipStatusClass::data_follows:
    case ScipStatusClass::already:
    case ScipStatusClass::resumed: break;
  }
  return Error::device_error;
}

void HokuyoScanner::note_status_error(std::string_view cmd, std::array<char, 2> code) {
  counters_.status_errors.fetch_add(1, std::memory_order_relaxed);
  last_status_.code = code;
  last_status_.name = status_name(std::string_view(code.data(), 2));
  last_status_.cmd = {cmd.size() > 0 ? cmd[0] : ' ', cmd.size() > 1 ? cmd[1] : ' '};
}

void HokuyoScanner::count_fault() {
  if (parser_.fault() == ScipFault::bad_checksum) {
    counters_.bad_checksums.fetch_add(1, std::memory_order_relaxed);
  } else {
    counters_.truncated_lines.fetch_add(1, std::memory_order_relaxed);
  }
  if (streaming_) counters_.scans_dropped.fetch_add(1, std::memory_order_relaxed);
}

Result<std::size_t> HokuyoScanner::fill(Nanoseconds timeout_ns) {
  rx_pos_ = 0;
  rx_len_ = 0;
  auto n = transport_->read(rx_, timeout_ns);
  if (!n) return n;
  // Stamp on arrival, before any parsing.
  rx_stamp_ns_ = clock_.now_ns();
  rx_len_ = *n;
  return n;
}

template <typename OnReply>
Result<HokuyoScanner::CommandReply> HokuyoScanner::command(std::string_view cmd, Nanoseconds timeout_ns,
                                                           OnReply&& on_reply) {
  std::array<std::uint8_t, 32> line{};
  if (cmd.size() + 1 > line.size()) return fail(Error::invalid_argument);
  std::copy(cmd.begin(), cmd.end(), line.begin());
  line[cmd.size()] = '\n';
  if (auto w = transport_->write(std::span(line.data(), cmd.size() + 1), timeout_ns); !w) {
    return std::unexpected(w.error());
  }
  const Nanoseconds deadline = clock_.now_ns() + timeout_ns;
  for (;;) {
    while (rx_pos_ < rx_len_) {
      if (!parser_.in_block()) block_start_ns_ = rx_stamp_ns_;
      ScipEvent ev = ScipEvent::none;
      rx_pos_ += parser_.feed(std::span(rx_.data() + rx_pos_, rx_len_ - rx_pos_), ev);
      if (ev == ScipEvent::fault) count_fault();
      if (ev != ScipEvent::reply) continue;  // scans of an old stream, replies to old commands
      const ScipReplyView r = parser_.reply();
      if (!echo_matches(r.echo, cmd)) continue;
      CommandReply out;
      out.status = {r.status[0], r.status[1]};
      out.cls = classify_status(cmd.substr(0, 2), r.status);
      out.arrival_ns = block_start_ns_;
      on_reply(r);
      return out;
    }
    const Nanoseconds remaining = deadline - clock_.now_ns();
    if (remaining <= 0) return fail(Error::timeout);
    if (auto n = fill(remaining); !n) return std::unexpected(n.error());
  }
}

Result<HokuyoScanner::CommandReply> HokuyoScanner::command(std::string_view cmd, Nanoseconds timeout_ns) {
  return command(cmd, timeout_ns, [](const ScipReplyView&) {});
}

Status HokuyoScanner::identify() {
  auto apply = [this](const ScipReplyView& r) { apply_info_lines(r.lines, info_); };
  auto vv = command("VV", config_.command_timeout_ns, apply);
  if (vv && vv->cls != ScipStatusClass::ok) note_status_error("VV", vv->status);
  if (!vv || vv->cls != ScipStatusClass::ok) {
    if (!vv && vv.error() == Error::not_connected) return fail(Error::not_connected);
    // A sensor in SCIP 1.1 mode does not understand VV: switch it to SCIP 2.0 and ask again.
    (void)command("SCIP2.0", kFlushTimeoutNs);
    vv = command("VV", config_.command_timeout_ns, apply);
    if (!vv) return std::unexpected(vv.error());
    if (vv->cls != ScipStatusClass::ok) {
      note_status_error("VV", vv->status);
      return fail(error_for(vv->cls));
    }
  }
  for (const std::string_view c : {std::string_view("PP"), std::string_view("II")}) {
    auto r = command(c, config_.command_timeout_ns, apply);
    if (!r) return std::unexpected(r.error());
    if (r->cls != ScipStatusClass::ok) {
      note_status_error(c, r->status);
      return fail(error_for(r->cls));
    }
  }
  if (!info_.has_parameters()) return fail(Error::parse_error);
  return ok();
}

void HokuyoScanner::sync_time() {
  model_.reset();
  auto tm0 = command("TM0", config_.command_timeout_ns);
  if (!tm0) return;
  if (tm0->cls != ScipStatusClass::ok && tm0->cls != ScipStatusClass::already) {
    // Some firmware has no TM: the arrival-based estimate alone will have to do.
    note_status_error("TM", tm0->status);
    return;
  }
  for (int i = 0; i < config_.tm_exchanges; ++i) {
    std::uint32_t raw = 0;
    bool have = false;
    const Nanoseconds sent_ns = clock_.now_ns();
    auto r = command("TM1", config_.command_timeout_ns, [&](const ScipReplyView& v) {
      if (v.lines.size() == 1 && v.lines[0].size() == 4) {
        if (const auto s = scip_decode(v.lines[0])) {
          raw = *s;
          have = true;
        }
      }
    });
    if (!r) break;
    if (r->cls != ScipStatusClass::ok || !have) continue;
    model_.add_exchange(sent_ns, unwrapper_.unwrap(raw), r->arrival_ns);
  }
  (void)command("TM2", config_.command_timeout_ns);
}

Status HokuyoScanner::recover_abnormal() {
  // QT stops whatever runs, RS resets the sensor's settings and state (laser off).
  (void)command("QT", config_.command_timeout_ns);
  (void)command("RS", config_.command_timeout_ns);
  auto bm = command("BM", config_.command_timeout_ns);
  if (!bm) return std::unexpected(bm.error());
  if (bm->cls == ScipStatusClass::ok || bm->cls == ScipStatusClass::already) return ok();
  note_status_error("BM", bm->status);
  // Still abnormal: reboot. RB must come twice within a second to take effect; the sensor
  // then restarts and the reconnect logic finds it again.
  (void)command("RB", config_.command_timeout_ns);
  (void)command("RB", config_.command_timeout_ns);
  return fail(Error::device_error);
}

Status HokuyoScanner::prepare_stream_command() {
  const std::uint32_t first = config_.first_step.value_or(static_cast<std::uint16_t>(info_.amin));
  const std::uint32_t last = config_.last_step.value_or(static_cast<std::uint16_t>(info_.amax));
  if (first < info_.amin || last > info_.amax || first > last) return fail(Error::invalid_argument);
  if ((last - first) / config_.cluster + 1 > config_.max_steps) return fail(Error::capacity_exceeded);
  first_ = static_cast<std::uint16_t>(first);
  last_ = static_cast<std::uint16_t>(last);
  std::array<char, 24> buf{};
  // MD/ME: start, end, cluster, scan interval 0, number of scans 00 (endless).
  const int n =
      std::snprintf(buf.data(), buf.size(), "%s%04u%04u%02u000", config_.with_intensity ? "ME" : "MD", first,
                    last, static_cast<unsigned>(config_.cluster));
  stream_cmd_ = buf;
  stream_cmd_len_ = static_cast<std::size_t>(n);
  return ok();
}

Status HokuyoScanner::start_stream() {
  if (auto s = prepare_stream_command(); !s) return s;
  const std::string_view cmd(stream_cmd_.data(), stream_cmd_len_);
  for (int attempt = 0; attempt < 2; ++attempt) {
    auto r = command(cmd, config_.command_timeout_ns);
    if (!r) return std::unexpected(r.error());
    if (r->cls == ScipStatusClass::ok) {
      streaming_ = true;
      last_scan_ns_ = clock_.now_ns();
      return ok();
    }
    note_status_error(cmd, r->status);
    if (r->cls != ScipStatusClass::abnormal && r->cls != ScipStatusClass::denied) {
      return fail(error_for(r->cls));
    }
    // Abnormal state, or "denied in this state": reset the sensor and try once more.
    if (auto s = recover_abnormal(); !s) return s;
  }
  return fail(Error::device_error);
}

Status HokuyoScanner::handshake() {
  parser_.reset();
  rx_pos_ = rx_len_ = 0;
  streaming_ = false;
  // A stream left running by an earlier process would bury every reply: stop it first.
  if (auto qt = command("QT", kFlushTimeoutNs); !qt && qt.error() == Error::not_connected) {
    return fail(Error::not_connected);
  }
  if (auto s = identify(); !s) return s;
  if (config_.tm_exchanges > 0) sync_time();
  auto bm = command("BM", config_.command_timeout_ns);
  if (!bm) return std::unexpected(bm.error());
  if (bm->cls == ScipStatusClass::abnormal) {
    note_status_error("BM", bm->status);
    if (auto s = recover_abnormal(); !s) return s;
  } else if (bm->cls != ScipStatusClass::ok && bm->cls != ScipStatusClass::already) {
    note_status_error("BM", bm->status);
    return fail(error_for(bm->cls));
  }
  return start_stream();
}

Status HokuyoScanner::connect() {
  if (auto s = transport_->open(config_.command_timeout_ns); !s) return s;
  if (auto s = handshake(); !s) {
    transport_->close();
    return s;
  }
  connected_ = true;
  return ok();
}

Status HokuyoScanner::start() {
  auto s = connect();
  if (s) {
    started_ = true;
    backoff_ns_ = config_.backoff_initial_ns;
  }
  return s;
}

Status HokuyoScanner::listen(const SensorInfo& assumed) {
  info_ = assumed;
  if (!info_.has_parameters()) return fail(Error::invalid_argument);
  if (auto s = transport_->open(config_.command_timeout_ns); !s) return s;
  passive_ = true;
  parser_.reset();
  rx_pos_ = rx_len_ = 0;
  model_.reset();
  // The window and the stream command this configuration would send, so that the
  // recorded stream's echo is recognised as ours.
  if (auto s = prepare_stream_command(); !s) return s;
  started_ = connected_ = streaming_ = true;
  last_scan_ns_ = clock_.now_ns();
  return ok();
}

void HokuyoScanner::stop() {
  if (connected_ && !passive_) (void)command("QT", kFlushTimeoutNs);
  transport_->close();
  connected_ = false;
  streaming_ = false;
  started_ = false;
}

void HokuyoScanner::lose_connection(bool timed_out) {
  if (timed_out) counters_.timeouts.fetch_add(1, std::memory_order_relaxed);
  if (parser_.reset() && streaming_) {
    // The link died inside a block: that scan is lost.
    counters_.truncated_lines.fetch_add(1, std::memory_order_relaxed);
    counters_.scans_dropped.fetch_add(1, std::memory_order_relaxed);
  }
  rx_pos_ = rx_len_ = 0;
  transport_->close();
  connected_ = false;
  streaming_ = false;
  backoff_ns_ = config_.backoff_initial_ns;
  next_attempt_ns_ = clock_.now_ns() + backoff_ns_;
}

bool HokuyoScanner::convert_scan(LaserScan& out) {
  const ScipScanView v = parser_.scan();
  const std::string_view want(stream_cmd_.data(), stream_cmd_len_);
  if (!echo_matches(v.echo, want)) return false;
  const std::int64_t stamp_ms = unwrapper_.unwrap(v.stamp_ms);
  const bool frozen = have_stamp_ && stamp_ms <= last_stamp_ms_;
  if (frozen) {
    counters_.frozen_stamps.fetch_add(1, std::memory_order_relaxed);
  } else {
    model_.add_arrival(stamp_ms, block_start_ns_);
  }
  have_stamp_ = true;
  last_stamp_ms_ = stamp_ms;

  const Nanoseconds step_ns = info_.step_period_ns();
  // The stamp marks the start of the sweep at step 0; our first step comes later. With a
  // frozen stamp the sensor's clock says nothing: fall back on the arrival time.
  const Nanoseconds sweep_ns =
      (frozen || !model_.synced()) ? block_start_ns_ - info_.scan_period_ns() : model_.to_host_ns(stamp_ms);
  out.scan_index = counters_.scans_ok.load(std::memory_order_relaxed);
  out.sensor_stamp_ms = stamp_ms;
  out.host_stamp_ns = sweep_ns + static_cast<Nanoseconds>(first_) * step_ns;
  out.step_period_ns = step_ns * config_.cluster;

  const std::size_t n = v.range_mm.size();
  if (out.steps.capacity() < n) out.steps.reserve(config_.max_steps);  // first call only
  out.steps.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double half_cluster = (static_cast<double>(config_.cluster) - 1.0) / 2.0;
  for (std::size_t i = 0; i < n; ++i) {
    LaserStep& s = out.steps[i];
    const auto step = static_cast<std::uint32_t>(first_ + i * config_.cluster);
    s.step = static_cast<std::uint16_t>(step);
    // A cluster's value belongs to the middle of the steps it merges.
    s.angle_rad = static_cast<float>(info_.angle_rad(step) + half_cluster * 2.0 * 3.14159265358979323846 /
                                                                 static_cast<double>(info_.ares));
    const std::uint32_t r = v.range_mm[i];
    if (r < info_.dmin_mm) {
      s.error_code = r == 0 ? kRangeCodeZero : static_cast<std::uint16_t>(std::min<std::uint32_t>(r, 0xFFFE));
      s.range_m = nan;
    } else {
      s.error_code = 0;
      s.range_m = static_cast<float>(r) * 0.001F;
    }
    s.intensity = v.intensity.empty() ? nan : static_cast<float>(v.intensity[i]);
  }
  return true;
}

Result<bool> HokuyoScanner::read_scan(LaserScan& out, Nanoseconds timeout_ns) {
  if (!started_) return fail(Error::not_connected);
  const Nanoseconds deadline = clock_.now_ns() + timeout_ns;
  if (!connected_) {
    sleep_bounded(std::min(next_attempt_ns_, deadline) - clock_.now_ns());
    if (clock_.now_ns() < next_attempt_ns_) return fail(Error::not_connected);
    if (auto s = connect(); !s) {
      backoff_ns_ = std::min(backoff_ns_ * 2, config_.backoff_max_ns);
      next_attempt_ns_ = clock_.now_ns() + backoff_ns_;
      return fail(Error::not_connected);
    }
    counters_.reconnects.fetch_add(1, std::memory_order_relaxed);
    backoff_ns_ = config_.backoff_initial_ns;
  }
  const std::string_view stream_cmd(stream_cmd_.data(), stream_cmd_len_);
  for (;;) {
    while (rx_pos_ < rx_len_) {
      if (!parser_.in_block()) block_start_ns_ = rx_stamp_ns_;
      ScipEvent ev = ScipEvent::none;
      rx_pos_ += parser_.feed(std::span(rx_.data() + rx_pos_, rx_len_ - rx_pos_), ev);
      if (ev == ScipEvent::fault) {
        count_fault();
      } else if (ev == ScipEvent::scan) {
        if (convert_scan(out)) {
          counters_.scans_ok.fetch_add(1, std::memory_order_relaxed);
          last_scan_ns_ = clock_.now_ns();
          return true;
        }
        counters_.scans_dropped.fetch_add(1, std::memory_order_relaxed);  // not our window
      } else if (ev == ScipEvent::reply) {
        const ScipReplyView r = parser_.reply();
        if (passive_) {
          // A recording: the handshake's replies tell the sensor's parameters; any
          // status of ours (an abnormal state included) was handled when it was live.
          if (r.echo.starts_with("PP") || r.echo.starts_with("VV") || r.echo.starts_with("II")) {
            (void)apply_info_lines(r.lines, info_);
          }
          if (echo_matches(r.echo, stream_cmd)) {
            const ScipStatusClass cls = classify_status(stream_cmd.substr(0, 2), r.status);
            if (cls != ScipStatusClass::ok && cls != ScipStatusClass::resumed) {
              note_status_error(stream_cmd, {r.status[0], r.status[1]});
              counters_.scans_dropped.fetch_add(1, std::memory_order_relaxed);
            }
          }
          continue;
        }
        if (!echo_matches(r.echo, stream_cmd)) continue;
        const ScipStatusClass cls = classify_status(stream_cmd.substr(0, 2), r.status);
        if (cls == ScipStatusClass::ok || cls == ScipStatusClass::resumed) continue;
        // A scan the sensor could not take: it says why instead of sending data.
        note_status_error(stream_cmd, {r.status[0], r.status[1]});
        counters_.scans_dropped.fetch_add(1, std::memory_order_relaxed);
        if (cls == ScipStatusClass::abnormal) {
          streaming_ = false;
          Status s = recover_abnormal();
          if (s) s = start_stream();
          if (!s) {
            lose_connection(false);
            return fail(Error::not_connected);
          }
        }
      }
    }
    const Nanoseconds now = clock_.now_ns();
    if (passive_) {
      // A recording has no link to lose: silence is the recording's gap. Whatever
      // partial block is pending stays until more bytes come.
      if (rx_pos_ >= rx_len_) {
        auto n = fill(0);
        if (!n) return fail(Error::not_connected);  // the recording ended
        if (*n == 0) return false;
      }
      continue;
    }
    if (now - last_scan_ns_ > config_.stream_timeout_ns) {
      lose_connection(true);  // the stream went silent
      return fail(Error::not_connected);
    }
    const Nanoseconds remaining = deadline - now;
    if (remaining <= 0) break;
    auto n = fill(std::min(remaining, config_.stream_timeout_ns));
    if (!n) {
      lose_connection(false);
      return fail(Error::not_connected);
    }
  }
  counters_.timeouts.fetch_add(1, std::memory_order_relaxed);
  return false;
}

LaserScannerCounters HokuyoScanner::counters() const {
  LaserScannerCounters c;
  c.scans_ok = counters_.scans_ok.load(std::memory_order_relaxed);
  c.scans_dropped = counters_.scans_dropped.load(std::memory_order_relaxed);
  c.bad_checksums = counters_.bad_checksums.load(std::memory_order_relaxed);
  c.truncated_lines = counters_.truncated_lines.load(std::memory_order_relaxed);
  c.status_errors = counters_.status_errors.load(std::memory_order_relaxed);
  c.reconnects = counters_.reconnects.load(std::memory_order_relaxed);
  c.timeouts = counters_.timeouts.load(std::memory_order_relaxed);
  c.frozen_stamps = counters_.frozen_stamps.load(std::memory_order_relaxed);
  return c;
}

}  // namespace footing::hal::hokuyo
