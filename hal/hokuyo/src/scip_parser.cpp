#include "footing/hal/hokuyo/scip_parser.hpp"

#include <algorithm>

#include "footing/hal/hokuyo/scip_codec.hpp"

namespace footing::hal::hokuyo {
namespace {

constexpr std::size_t kMaxDataLineChars = 64;  // SCIP splits data into lines of 64 + checksum

constexpr bool is_upper(char c) noexcept { return c >= 'A' && c <= 'Z'; }

// A line "payload c": true when c is the checksum of the payload. KEY:VALUE lines end in
// ';' before the checksum; the specification sums without the ';', some firmware with it.
bool checksum_ok(std::string_view line, bool allow_semicolon) noexcept {
  if (line.size() < 2) return false;
  const std::string_view payload = line.substr(0, line.size() - 1);
  const char c = line.back();
  if (scip_checksum(payload) == c) return true;
  return allow_semicolon && payload.back() == ';' &&
         scip_checksum(payload.substr(0, payload.size() - 1)) == c;
}

}  // namespace

bool parse_scan_command(std::string_view echo, ScipScanCommand& out) noexcept {
  // Drop an optional string tag (";tag") the host may have appended.
  if (const auto semi = echo.find(';'); semi != std::string_view::npos) echo = echo.substr(0, semi);
  if (echo.size() < 12) return false;
  const char a = echo[0];
  const char b = echo[1];
  const bool streaming = a == 'M';
  if ((a != 'M' && a != 'G') || (b != 'D' && b != 'E' && b != 'S')) return false;
  if (echo.size() != (streaming ? 15U : 12U)) return false;
  const auto start = parse_decimal(echo.substr(2, 4));
  const auto end = parse_decimal(echo.substr(6, 4));
  const auto cluster = parse_decimal(echo.substr(10, 2));
  if (!start || !end || !cluster || *end < *start || *end > 0xFFFFU) return false;
  ScipScanCommand c{};
  c.cmd[0] = a;
  c.cmd[1] = b;
  c.start_step = static_cast<std::uint16_t>(*start);
  c.end_step = static_cast<std::uint16_t>(*end);
  c.cluster = static_cast<std::uint16_t>(*cluster == 0 ? 1 : *cluster);
  c.encoding_chars = b == 'S' ? 2 : 3;
  c.with_intensity = b == 'E';
  if (streaming) {
    if (!parse_decimal(echo.substr(12, 1))) return false;
    const auto remaining = parse_decimal(echo.substr(13, 2));
    if (!remaining) return false;
    c.remaining_scans = static_cast<std::uint8_t>(*remaining);
  }
  out = c;
  return true;
}

ScipParser::ScipParser(std::size_t max_values) : range_mm_(max_values), intensity_(max_values) {}

bool ScipParser::reset() noexcept {
  const bool lost = in_block() && state_ != State::skip;
  state_ = State::echo;
  line_len_ = 0;
  line_overflow_ = false;
  echo_len_ = 0;
  return lost;
}

std::size_t ScipParser::feed(std::span<const std::uint8_t> bytes, ScipEvent& event) noexcept {
  event = ScipEvent::none;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const char c = static_cast<char>(bytes[i]);
    if (c != '\n') {
      if (line_len_ < line_.size()) {
        line_[line_len_++] = c;
      } else {
        line_overflow_ = true;
      }
      continue;
    }
    if (line_len_ == 0 && !line_overflow_) {
      on_empty_line(event);
    } else {
      on_line(event);
    }
    line_len_ = 0;
    line_overflow_ = false;
    if (event != ScipEvent::none) return i + 1;
  }
  return bytes.size();
}

void ScipParser::fail(ScipFault f, ScipEvent& event) noexcept {
  fault_ = f;
  switch (f) {
    case ScipFault::bad_checksum: ++counters_.bad_checksums; break;
    case ScipFault::truncated: ++counters_.truncated; break;
    case ScipFault::malformed: ++counters_.malformed; break;
  }
  event = ScipEvent::fault;
  state_ = State::skip;
}

void ScipParser::on_line(ScipEvent& event) noexcept {
  const std::string_view line(line_.data(), line_len_);
  if (state_ == State::skip) return;
  if (line_overflow_) return fail(ScipFault::malformed, event);

  switch (state_) {
    case State::echo: {
      std::copy(line.begin(), line.end(), echo_.begin());
      echo_len_ = line.size();
      text_len_ = 0;
      line_count_ = 0;
      chars_seen_ = 0;
      carry_ = 0;
      carry_chars_ = 0;
      values_done_ = 0;
      // Echoes start with a two-letter command; anything else is the tail of a block
      // we lost the start of.
      if (line.size() < 2 || !is_upper(line[0]) || !is_upper(line[1])) {
        return fail(ScipFault::malformed, event);
      }
      scan_capable_ = parse_scan_command(line, command_);
      state_ = State::status;
      return;
    }
    case State::status: {
      if (line.size() != 3) return fail(ScipFault::truncated, event);
      if (!checksum_ok(line, false)) return fail(ScipFault::bad_checksum, event);
      status_ = {line[0], line[1]};
      const std::string_view st(status_.data(), 2);
      const bool data = scan_capable_ && (st == "99" || (command_.cmd[0] == 'G' && st == "00"));
      if (!data) {
        state_ = State::lines;
        return;
      }
      const std::size_t values = command_.value_count();
      if (values > range_mm_.size()) return fail(ScipFault::malformed, event);
      chars_expected_ = values * (command_.with_intensity ? 2U : 1U) * command_.encoding_chars;
      state_ = State::stamp;
      return;
    }
    case State::lines: {
      if (!checksum_ok(line, true)) return fail(ScipFault::bad_checksum, event);
      std::string_view payload = line.substr(0, line.size() - 1);
      if (!payload.empty() && payload.back() == ';') payload.remove_suffix(1);
      if (line_count_ >= lines_.size() || text_len_ + payload.size() > text_.size()) {
        return fail(ScipFault::malformed, event);
      }
      std::copy(payload.begin(), payload.end(), text_.begin() + static_cast<std::ptrdiff_t>(text_len_));
      lines_[line_count_++] = std::string_view(text_.data() + text_len_, payload.size());
      text_len_ += payload.size();
      return;
    }
    case State::stamp: {
      if (line.size() != 5) return fail(ScipFault::truncated, event);
      if (!checksum_ok(line, false)) return fail(ScipFault::bad_checksum, event);
      const auto stamp = scip_decode(line.substr(0, 4));
      if (!stamp) return fail(ScipFault::malformed, event);
      stamp_ms_ = *stamp;
      state_ = chars_expected_ == 0 ? State::end : State::data;
      return;
    }
    case State::data: {
      const std::size_t remaining = chars_expected_ - chars_seen_;
      const std::size_t want = std::min(remaining, kMaxDataLineChars);
      // Length first: a line cut short usually also fails its checksum, but "truncated"
      // is the better diagnosis.
      if (line.size() != want + 1) return fail(ScipFault::truncated, event);
      if (!checksum_ok(line, false)) return fail(ScipFault::bad_checksum, event);
      if (!take_data(line.substr(0, want))) return fail(ScipFault::malformed, event);
      chars_seen_ += want;
      if (chars_seen_ == chars_expected_) state_ = State::end;
      return;
    }
    case State::end:
      // More lines than the echo announced.
      return fail(ScipFault::malformed, event);
    case State::skip:
      return;
  }
}

void ScipParser::on_empty_line(ScipEvent& event) noexcept {
  switch (state_) {
    case State::echo:
      return;  // a stray LF between blocks
    case State::skip:
      state_ = State::echo;
      return;
    case State::lines:
      ++counters_.replies;
      event = ScipEvent::reply;
      state_ = State::echo;
      return;
    case State::end:
      ++counters_.scans;
      event = ScipEvent::scan;
      state_ = State::echo;
      return;
    case State::status:
    case State::stamp:
    case State::data:
      // The block ended before its echo's promise: drop it. The empty line was the end
      // of the block, so the next line is an echo again.
      fail(ScipFault::truncated, event);
      state_ = State::echo;
      return;
  }
}

bool ScipParser::take_data(std::string_view payload) noexcept {
  const std::uint8_t enc = command_.encoding_chars;
  for (const char c : payload) {
    if (c < kScipCharMin || c > kScipCharMax) return false;
    carry_ = (carry_ << 6U) | static_cast<std::uint32_t>(c - kScipCharMin);
    if (++carry_chars_ < enc) continue;
    if (command_.with_intensity) {
      const std::size_t i = values_done_ / 2;
      if (values_done_ % 2 == 0) {
        range_mm_[i] = carry_;
      } else {
        intensity_[i] = carry_;
      }
    } else {
      range_mm_[values_done_] = carry_;
    }
    ++values_done_;
    carry_ = 0;
    carry_chars_ = 0;
  }
  return true;
}

ScipReplyView ScipParser::reply() const noexcept {
  return {echo(), std::string_view(status_.data(), 2),
          std::span<const std::string_view>(lines_.data(), line_count_)};
}

ScipScanView ScipParser::scan() const noexcept {
  const std::size_t n = command_.value_count();
  ScipScanView v{};
  v.echo = echo();
  v.status = std::string_view(status_.data(), 2);
  v.command = command_;
  v.stamp_ms = stamp_ms_;
  v.range_mm = std::span<const std::uint32_t>(range_mm_.data(), n);
  if (command_.with_intensity) v.intensity = std::span<const std::uint32_t>(intensity_.data(), n);
  return v;
}

}  // namespace footing::hal::hokuyo
