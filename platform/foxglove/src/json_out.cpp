#include "footing/foxglove/json_out.hpp"

#include <charconv>
#include <cmath>

namespace footing::foxglove {

void JsonOut::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_) out_.push_back(',');
  first_ = false;
}

JsonOut& JsonOut::begin_object() {
  separate();
  out_.push_back('{');
  first_ = true;
  return *this;
}

JsonOut& JsonOut::end_object() {
  out_.push_back('}');
  first_ = false;
  return *this;
}

JsonOut& JsonOut::begin_array() {
  separate();
  out_.push_back('[');
  first_ = true;
  return *this;
}

JsonOut& JsonOut::end_array() {
  out_.push_back(']');
  first_ = false;
  return *this;
}

JsonOut& JsonOut::key(std::string_view k) {
  string(k);
  out_.push_back(':');
  after_key_ = true;
  return *this;
}

JsonOut& JsonOut::string(std::string_view s) {
  separate();
  out_.push_back('"');
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out_.push_back('\\');
      out_.push_back(c);
    } else if (u < 0x20) {
      static constexpr char kHex[] = "0123456789abcdef";
      out_ += "\\u00";
      out_.push_back(kHex[u >> 4]);
      out_.push_back(kHex[u & 0xF]);
    } else {
      out_.push_back(c);  // UTF-8 passes through
    }
  }
  out_.push_back('"');
  return *this;
}

JsonOut& JsonOut::number(double v) {
  separate();
  if (!std::isfinite(v)) {
    ++non_finite_;
    out_.push_back('0');
    return *this;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, r.ptr);
  return *this;
}

JsonOut& JsonOut::integer(std::int64_t v) {
  separate();
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, r.ptr);
  return *this;
}

JsonOut& JsonOut::unsigned_integer(std::uint64_t v) {
  separate();
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, r.ptr);
  return *this;
}

JsonOut& JsonOut::boolean(bool v) {
  separate();
  out_ += v ? "true" : "false";
  return *this;
}

JsonOut& JsonOut::null() {
  separate();
  out_ += "null";
  return *this;
}

JsonOut& JsonOut::base64(std::span<const std::byte> bytes) {
  separate();
  out_.push_back('"');
  append_base64(out_, bytes);
  out_.push_back('"');
  return *this;
}

JsonOut& JsonOut::time(Nanoseconds stamp_ns) {
  const Nanoseconds t = stamp_ns < 0 ? 0 : stamp_ns;
  begin_object();
  key("sec").integer(t / kNsPerS);
  key("nsec").integer(t % kNsPerS);
  return end_object();
}

void append_base64(std::string& out, std::span<const std::byte> bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t n = bytes.size();
  out.reserve(out.size() + (n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const auto v = (std::to_integer<std::uint32_t>(bytes[i]) << 16) |
                   (std::to_integer<std::uint32_t>(bytes[i + 1]) << 8) |
                   std::to_integer<std::uint32_t>(bytes[i + 2]);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  if (i < n) {
    std::uint32_t v = std::to_integer<std::uint32_t>(bytes[i]) << 16;
    if (i + 1 < n) v |= std::to_integer<std::uint32_t>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
}

}  // namespace footing::foxglove
