// Little-endian byte writer and reader and the CRC-32 for Footing's binary files (the
// intensity model, the obstacle model: docs/file-formats.md). Every field goes through
// Boost.Endian's endian_store/endian_load (explicit byte order, no alignment needed), so a
// file is the same on every target whatever its own byte order; the CRC is Boost's
// crc_32_type. Header-only: the including library links footing_dep::boost.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <boost/crc.hpp>
#include <boost/endian/conversion.hpp>

namespace footing::le_bytes {

// Appends fields to a byte vector.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v); }
  void u32(std::uint32_t v) { le(v); }
  void f64(double v) { le(std::bit_cast<std::uint64_t>(v)); }  // IEEE 754 binary64 bits
  void bytes(std::string_view s) { out_.insert(out_.end(), s.begin(), s.end()); }

 private:
  template <typename U>
  void le(U v) {
    std::uint8_t b[sizeof(U)];
    boost::endian::endian_store<U, sizeof(U), boost::endian::order::little>(b, v);
    out_.insert(out_.end(), b, b + sizeof(U));
  }
  std::vector<std::uint8_t>& out_;
};

// Reads fields from a byte span. A read past the end gives 0 (or "") and clears ok(); the
// caller checks ok() once per section.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return in_.size() - pos_; }
  std::uint8_t u8() { return le<std::uint8_t>(); }
  std::uint16_t u16() { return le<std::uint16_t>(); }
  std::uint32_t u32() { return le<std::uint32_t>(); }
  double f64() { return std::bit_cast<double>(le<std::uint64_t>()); }
  std::string str(std::size_t n) {
    if (remaining() < n) {
      ok_ = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n);
    pos_ += n;
    return s;
  }

 private:
  template <typename U>
  U le() {
    if (remaining() < sizeof(U)) {
      ok_ = false;
      return 0;
    }
    const U v = boost::endian::endian_load<U, sizeof(U), boost::endian::order::little>(in_.data() + pos_);
    pos_ += sizeof(U);
    return v;
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

inline std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace footing::le_bytes
