#include "footing/platform/candump_log.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "footing/core/time_math.hpp"

namespace footing::platform {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000U;  // CAN_ERR_FLAG in linux/can.h
constexpr std::uint32_t kEffMask = 0x1FFFFFFFU;

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool valid_fd_len(std::size_t n) noexcept {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

}  // namespace

std::string format_candump_line(const hal::CanFrame& frame, std::string_view iface, Nanoseconds stamp_ns) {
  // candump's stamp has no sign: a stamp before the epoch is written as 0.
  const Nanoseconds us_total = std::max<Nanoseconds>(stamp_ns, 0) / kNsPerUs;
  char head[48];
  std::snprintf(head, sizeof head, "(%lld.%06lld) ", static_cast<long long>(us_total / 1'000'000),
                static_cast<long long>(us_total % 1'000'000));
  std::string out = head;
  out.append(iface);
  out.push_back(' ');
  char id[16];
  if (frame.error_frame) {
    std::snprintf(id, sizeof id, "%08X", (frame.id & kEffMask) | kErrFlag);
  } else if (frame.extended) {
    std::snprintf(id, sizeof id, "%08X", frame.id & kEffMask);
  } else {
    std::snprintf(id, sizeof id, "%03X", frame.id & 0x7FFU);
  }
  out += id;
  out += frame.fd ? "##0" : "#";
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::size_t i = 0; i < frame.len && i < frame.data.size(); ++i) {
    out.push_back(kHex[frame.data[i] >> 4]);
    out.push_back(kHex[frame.data[i] & 0xF]);
  }
  return out;
}

Result<CandumpRecord> parse_candump_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  CandumpRecord rec;
  // "(seconds.micros)"
  if (line.size() < 4 || line.front() != '(') return fail(Error::parse_error);
  const auto close = line.find(')');
  const auto dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close)
    return fail(Error::parse_error);
  const auto sec_txt = line.substr(1, dot - 1);
  const auto usec_txt = line.substr(dot + 1, close - dot - 1);
  // Digits only (no sign, no blanks): from_chars took "-00001" as a number and left a
  // field too long for it at 0. The microseconds are exactly 6 digits, as candump
  // writes them; the seconds any number of digits, at most kMaxStampSeconds.
  const auto all_digits = [](std::string_view t) {
    for (char c : t)
      if (c < '0' || c > '9') return false;
    return !t.empty();
  };
  if (usec_txt.size() != 6 || !all_digits(sec_txt) || !all_digits(usec_txt)) return fail(Error::parse_error);
  const auto value = [](std::string_view t) {
    std::int64_t v = 0;
    for (char c : t) v = v * 10 + (c - '0');  // callers pass <= 10 digits: fits
    return v;
  };
  auto sec_digits = sec_txt.substr(std::min(sec_txt.find_first_not_of('0'), sec_txt.size()));
  if (sec_digits.size() > 10) return fail(Error::out_of_range);
  const auto stamp = stamp_from_seconds_micros(value(sec_digits), value(usec_txt));
  if (!stamp) return fail(Error::out_of_range);
  rec.stamp_ns = *stamp;
  // " iface "
  auto rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return fail(Error::parse_error);
  rest.remove_prefix(1);
  const auto sp = rest.find(' ');
  if (sp == 0 || sp == std::string_view::npos) return fail(Error::parse_error);
  rec.iface = std::string(rest.substr(0, sp));
  rest = rest.substr(sp + 1);
  // "ID#DATA" / "ID##F DATA" / "ID#R"
  const auto hash = rest.find('#');
  if (hash == std::string_view::npos || hash == 0) return fail(Error::parse_error);
  const auto id_txt = rest.substr(0, hash);
  if (id_txt.size() != 3 && id_txt.size() != 8) return fail(Error::parse_error);
  std::uint32_t id = 0;
  for (char c : id_txt) {
    const int v = hex_value(c);
    if (v < 0) return fail(Error::parse_error);
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  hal::CanFrame& f = rec.frame;
  f.stamp_ns = rec.stamp_ns;
  if (id_txt.size() == 8) {
    f.error_frame = (id & kErrFlag) != 0;
    f.extended = !f.error_frame;
    f.id = id & kEffMask;
  } else {
    if (id > 0x7FFU) return fail(Error::parse_error);
    f.id = id;
  }
  auto data = rest.substr(hash + 1);
  if (!data.empty() && data.front() == '#') {
    f.fd = true;
    data.remove_prefix(1);
    if (data.empty() || hex_value(data.front()) < 0) return fail(Error::parse_error);
    data.remove_prefix(1);  // FD flags digit (BRS/ESI): not kept
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    rec.remote = true;
    return rec;
  }
  if (data.size() % 2 != 0) return fail(Error::parse_error);
  const std::size_t n = data.size() / 2;
  if (n > (f.fd ? 64U : 8U) || (f.fd && !valid_fd_len(n))) return fail(Error::parse_error);
  for (std::size_t i = 0; i < n; ++i) {
    const int hi = hex_value(data[2 * i]);
    const int lo = hex_value(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return fail(Error::parse_error);
    f.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  f.len = static_cast<std::uint8_t>(n);
  return rec;
}

}  // namespace footing::platform
