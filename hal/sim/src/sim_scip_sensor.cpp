// The simulated sensor's own SCIP encoder. It shares no code with the driver's parser on
// purpose: a misunderstanding of the protocol in one should not be mirrored in the other
// (the real captures check the parser; this checks the driver end to end).
#include "footing/hal/sim/sim_scip_sensor.hpp"

#include <algorithm>
#include <cstdio>

namespace footing::hal::sim {
namespace {

constexpr std::uint32_t kStampMask = (1U << 24U) - 1U;
constexpr std::size_t kLineChars = 64;

char sum_char(std::string_view s) {
  unsigned sum = 0;
  for (char c : s) sum += static_cast<unsigned char>(c);
  return static_cast<char>((sum & 0x3FU) + 0x30U);
}

void encode(std::uint32_t v, int chars, std::string& out) {
  for (int i = chars - 1; i >= 0; --i) {
    out.push_back(static_cast<char>(((v >> (6 * i)) & 0x3FU) + 0x30U));
  }
}

bool digits(std::string_view s, std::uint32_t& v) {
  v = 0;
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint32_t>(c - '0');
  }
  return true;
}

}  // namespace

void PatternRangeSource::fill_scan(std::uint64_t scan_index, std::uint16_t first_step, std::uint16_t cluster,
                                   std::span<std::uint32_t> range_mm, std::span<std::uint32_t> intensity) {
  for (std::size_t i = 0; i < range_mm.size(); ++i) {
    const std::uint64_t step = first_step + i * cluster;
    std::uint32_t r = static_cast<std::uint32_t>(500 + (step * 7 + scan_index * 13) % 4000);
    if (step % 97 == 0) r = 0;
    if (step % 89 == 0) r = 7;
    range_mm[i] = r;
    if (i < intensity.size()) intensity[i] = static_cast<std::uint32_t>(100 + (step * 31 + scan_index * 5) % 15000);
  }
}

SimScipSensor::SimScipSensor(SimSensorModel model, RangeSource& source)
    : model_(std::move(model)), source_(source) {}

std::uint32_t SimScipSensor::stamp_ms() const noexcept {
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(model_.initial_stamp_ms) + elapsed_ms_) & kStampMask;
}

void SimScipSensor::inject(SimFault fault) { faults_.push_back(fault); }

void SimScipSensor::override_next(std::string_view cmd, std::string_view status) {
  overrides_.emplace_back(std::string(cmd.substr(0, 2)), std::string(status));
}

bool SimScipSensor::take_disconnect() noexcept {
  const bool d = disconnect_;
  disconnect_ = false;
  return d;
}

void SimScipSensor::on_disconnect() noexcept {
  streaming_ = false;
  tm_mode_ = false;
  input_.clear();
}

std::size_t SimScipSensor::take_output(std::vector<std::uint8_t>& out) {
  const std::size_t n = output_.size();
  out.insert(out.end(), output_.begin(), output_.end());
  output_.clear();
  return n;
}

void SimScipSensor::receive(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    const char c = static_cast<char>(b);
    if (c == '\n' || c == '\r') {
      if (!input_.empty()) on_command(input_);
      input_.clear();
    } else if (input_.size() < 64) {
      input_.push_back(c);
    }
  }
}

void SimScipSensor::put_line(std::string_view payload, bool with_checksum) {
  output_.insert(output_.end(), payload.begin(), payload.end());
  if (with_checksum) output_.push_back(static_cast<std::uint8_t>(sum_char(payload)));
  output_.push_back('\n');
}

void SimScipSensor::reply(std::string_view echo, std::string_view status, std::span<const std::string> lines) {
  put_line(echo, false);
  put_line(status, true);
  for (const std::string& l : lines) {
    // KEY:VALUE; lines: the checksum covers the text without the ';' (SCIP 2.0).
    const std::string_view text = l;
    output_.insert(output_.end(), text.begin(), text.end());
    if (text.find(':') != std::string_view::npos) output_.push_back(';');
    output_.push_back(static_cast<std::uint8_t>(sum_char(text)));
    output_.push_back('\n');
  }
  output_.push_back('\n');
}

void SimScipSensor::on_command(std::string_view line) {
  ++counters_.commands;
  const std::string_view cmd = line.substr(0, std::min<std::size_t>(2, line.size()));
  if (!overrides_.empty() && overrides_.front().first == cmd) {
    const std::string status = overrides_.front().second;
    overrides_.pop_front();
    if (status == "0L") {
      abnormal_ = true;
      streaming_ = false;
    }
    reply(line, status);
    return;
  }
  auto num = [](std::uint32_t v) { return std::to_string(v); };
  if (line == "VV") {
    const std::string l[] = {"VEND:" + model_.vendor, "PROD:" + model_.product, "FIRM:" + model_.firmware,
                             "PROT:SCIP 2.0", "SERI:" + model_.serial};
    reply(line, "00", l);
  } else if (line == "PP") {
    const std::string l[] = {"MODL:" + model_.model, "DMIN:" + num(model_.dmin_mm), "DMAX:" + num(model_.dmax_mm),
                             "ARES:" + num(model_.ares), "AMIN:" + num(model_.amin), "AMAX:" + num(model_.amax),
                             "AFRT:" + num(model_.afrt), "SCAN:" + num(model_.scan_rpm)};
    reply(line, "00", l);
  } else if (line == "II") {
    char t[16];
    std::snprintf(t, sizeof t, "%06X", stamp_ms());
    const std::string l[] = {"MODL:" + model_.model,
                             std::string("LASR:") + (laser_on_ ? "ON" : "OFF"),
                             "SCSP:Initial(" + num(model_.scan_rpm) + "[rpm])",
                             "MESM:" + std::string(abnormal_ ? "ERROR" : "CLASSIC"),
                             "SBPS:USB Full Speed",
                             std::string("TIME:") + t,
                             std::string("STAT:") + (abnormal_ ? "Abnormal state" : "Sensor works well.")};
    reply(line, "00", l);
  } else if (line == "QT") {
    streaming_ = false;
    laser_on_ = false;
    reply(line, "00");
  } else if (line == "RS") {
    streaming_ = false;
    laser_on_ = false;
    abnormal_ = false;
    tm_mode_ = false;
    reply(line, "00");
  } else if (line == "RB") {
    // RB takes effect only when sent twice in a row.
    if (!rb_armed_) {
      rb_armed_ = true;
      reply(line, "01");
      return;
    }
    rb_armed_ = false;
    reply(line, "00");
    streaming_ = false;
    laser_on_ = false;
    abnormal_ = false;
    tm_mode_ = false;
    return;
  } else if (line == "BM") {
    if (abnormal_) {
      reply(line, "0L");
    } else {
      reply(line, laser_on_ ? "02" : "00");
      laser_on_ = true;
    }
  } else if (line == "TM0" || line == "TM1" || line == "TM2") {
    if (!model_.has_tm) {
      reply(line, "0E");
    } else if (line == "TM0") {
      reply(line, tm_mode_ ? "02" : "00");
      tm_mode_ = true;
    } else if (line == "TM2") {
      reply(line, tm_mode_ ? "00" : "03");
      tm_mode_ = false;
    } else if (!tm_mode_) {
      reply(line, "01");
    } else {
      std::string t;
      encode(stamp_ms(), 4, t);
      // The time line has no ';': its checksum covers the four characters.
      put_line(line, false);
      put_line("00", true);
      put_line(t, true);
      output_.push_back('\n');
    }
  } else if (line == "SCIP2.0") {
    reply(line, "0E");  // already speaking SCIP 2.0
  } else if (cmd == "MD" || cmd == "ME") {
    std::uint32_t first = 0, last = 0, cluster = 0, interval = 0, count = 0;
    if (line.size() != 15 || !digits(line.substr(2, 4), first) || !digits(line.substr(6, 4), last) ||
        !digits(line.substr(10, 2), cluster) || !digits(line.substr(12, 1), interval) ||
        !digits(line.substr(13, 2), count)) {
      reply(line, "0C");
    } else if (cmd == "ME" && !model_.has_intensity) {
      reply(line, "0E");
    } else if (abnormal_) {
      reply(line, "0L");
    } else if (tm_mode_) {
      reply(line, "10");
    } else if (first < model_.amin || last > model_.amax) {
      reply(line, "04");
    } else if (last < first) {
      reply(line, "05");
    } else {
      reply(line, "00");
      laser_on_ = true;
      streaming_ = true;
      stream_intensity_ = cmd == "ME";
      first_ = static_cast<std::uint16_t>(first);
      last_ = static_cast<std::uint16_t>(last);
      cluster_ = static_cast<std::uint16_t>(cluster == 0 ? 1 : cluster);
      remaining_ = static_cast<int>(count);
      stream_echo_ = std::string(line.substr(0, 13));
      next_scan_ms_ = elapsed_ms_ + model_.scan_period_ms;
    }
  } else if (cmd == "CR") {
    reply(line, "04");
  } else {
    ++counters_.unknown_commands;
    reply(line, "0E");
  }
  if (cmd != "RB") rb_armed_ = false;
}

void SimScipSensor::advance_to_ms(std::int64_t elapsed_ms) {
  if (elapsed_ms < elapsed_ms_) return;
  const std::int64_t now = elapsed_ms;
  // A long stall (debugger, overloaded host): skip the backlog rather than burst it.
  if (streaming_ && now - next_scan_ms_ > 10 * static_cast<std::int64_t>(model_.scan_period_ms)) {
    next_scan_ms_ = now;
  }
  while (streaming_ && next_scan_ms_ <= now) {
    elapsed_ms_ = next_scan_ms_;
    emit_scan();
    next_scan_ms_ += model_.scan_period_ms;
  }
  elapsed_ms_ = now;
}

void SimScipSensor::emit_scan() {
  const std::size_t n = static_cast<std::size_t>((last_ - first_) / cluster_ + 1);
  SentScan s;
  s.range_mm.resize(n);
  if (stream_intensity_) s.intensity.resize(n);
  source_.fill_scan(scan_index_, first_, cluster_, s.range_mm, s.intensity);
  ++scan_index_;

  const bool has_fault = !faults_.empty();
  const SimFault fault = has_fault ? faults_.front() : SimFault::flip_data_byte;
  if (has_fault) {
    faults_.pop_front();
    ++counters_.faults_injected;
  }
  if (has_fault && fault == SimFault::abnormal) {
    abnormal_ = true;
    streaming_ = false;
    reply(stream_echo_ + "00", "0L");
    return;
  }
  if (has_fault && fault == SimFault::stall) {
    streaming_ = false;
    return;
  }
  s.stamp_ms = (has_fault && fault == SimFault::freeze_stamp) ? last_stamp_ : stamp_ms();
  last_stamp_ = s.stamp_ms;

  std::string data;
  for (std::size_t i = 0; i < n; ++i) {
    encode(std::min<std::uint32_t>(s.range_mm[i], (1U << 18U) - 1U), 3, data);
    if (stream_intensity_) encode(std::min<std::uint32_t>(s.intensity[i], (1U << 18U) - 1U), 3, data);
  }
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < data.size(); at += kLineChars) {
    std::string l = data.substr(at, kLineChars);
    l.push_back(sum_char(l));
    lines.push_back(std::move(l));
  }
  if (has_fault && !lines.empty()) {
    const auto k = static_cast<std::size_t>(scan_index_ % lines.size());
    std::string& l = lines[k];
    switch (fault) {
      case SimFault::flip_data_byte: {
        // Never the first character: a flipped-to-LF there would end the block early and
        // split one fault into two.
        const auto pos = static_cast<std::size_t>(1 + (scan_index_ * 37U) % (l.size() - 2));
        l[pos] = static_cast<char>(static_cast<unsigned char>(l[pos]) ^ (1U << (scan_index_ % 7U)));
        s.corrupted = true;
        break;
      }
      case SimFault::bad_checksum: {
        char& c = l.back();
        c = static_cast<char>(c == 0x6F ? 0x30 : c + 1);
        s.corrupted = true;
        break;
      }
      case SimFault::truncate_line:
        l.resize(l.size() / 2);
        s.corrupted = true;
        break;
      case SimFault::disconnect_mid_scan:
      case SimFault::freeze_stamp:
      case SimFault::abnormal:
      case SimFault::stall:
        break;
    }
  }
  char rem[16];
  std::snprintf(rem, sizeof rem, "%02d", remaining_ > 0 ? std::min(remaining_ - 1, 99) : 0);
  const std::size_t block_start = output_.size();
  put_line(stream_echo_ + rem, false);
  put_line("99", true);
  std::string stamp;
  encode(s.stamp_ms, 4, stamp);
  put_line(stamp, true);
  for (const std::string& l : lines) put_line(l, false);
  output_.push_back('\n');
  if (has_fault && fault == SimFault::disconnect_mid_scan) {
    output_.resize(block_start + (output_.size() - block_start) / 2);
    s.corrupted = true;
    disconnect_ = true;
    streaming_ = false;
  }
  ++counters_.scans_sent;
  sent_.push_back(std::move(s));
  if (sent_.size() > model_.sent_history) sent_.pop_front();
  if (remaining_ > 0 && --remaining_ == 0) streaming_ = false;
}

}  // namespace footing::hal::sim
