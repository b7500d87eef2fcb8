// The saved map's file encoding (saved_map.hpp; layout in docs/file-formats.md, "Saved map
// file"). Every field little-endian through le_bytes (Boost.Endian), the CRC Boost's
// crc_32_type, as the obstacle model's file. A float32 is written as the u32 of its bits.
#include <bit>
#include <cstring>

#include "footing/core/le_bytes.hpp"
#include "footing/localisation/saved_map.hpp"

namespace footing::localisation {
namespace {

constexpr std::uint8_t kMagic[4] = {'F', 'T', 'L', 'M'};
constexpr std::size_t kHeaderBytes = 16;  // magic, version, payload size, crc32
// origin x, origin y (f64), cell size (f32), width, height (u32), note length (u16).
constexpr std::size_t kFixedPayloadBytes = 8 + 8 + 4 + 4 + 4 + 2;
constexpr std::size_t kCellBytes = 1 + 4 + 4 + 4 * 4;  // flags, elevation, variance, 4 probabilities

using le_bytes::crc32;
using le_bytes::Reader;
using le_bytes::Writer;

std::string hex(std::uint32_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 7; i >= 0; --i) s.push_back(kDigits[(v >> (4 * i)) & 0xFU]);
  return s;
}

void f32(Writer& w, float v) {
  w.u32(std::bit_cast<std::uint32_t>(v));
}
float f32(Reader& r) {
  return std::bit_cast<float>(r.u32());
}

}  // namespace

std::vector<std::uint8_t> encode_saved_map(const SavedMap& m) {
  std::vector<std::uint8_t> payload;
  payload.reserve(kFixedPayloadBytes + m.note.size() + kCellBytes * m.cells());
  Writer w(payload);
  w.f64(m.origin_x_m);
  w.f64(m.origin_y_m);
  f32(w, m.cell_m);
  w.u32(m.width);
  w.u32(m.height);
  w.u16(static_cast<std::uint16_t>(m.note.size()));
  w.bytes(m.note);
  for (std::size_t i = 0; i < m.cells(); ++i) {
    w.u8(m.flags[i]);
    f32(w, m.elevation_m[i]);
    f32(w, m.variance_m2[i]);
    for (const float p : m.probability[i]) f32(w, p);
  }
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + payload.size());
  Writer h(out);
  for (const std::uint8_t c : kMagic) h.u8(c);
  h.u32(kSavedMapFormatVersion);
  h.u32(static_cast<std::uint32_t>(payload.size()));
  h.u32(crc32(payload));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

Detailed<SavedMap> decode_saved_map(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kHeaderBytes) {
    return fail(Error::truncated,
                "file is " + std::to_string(bytes.size()) + " bytes, shorter than the 16-byte header");
  }
  if (std::memcmp(bytes.data(), kMagic, 4) != 0)
    return fail(Error::parse_error, "not a saved map (magic is not FTLM)");
  Reader h(bytes.subspan(4, kHeaderBytes - 4));
  const std::uint32_t version = h.u32();
  const std::uint32_t payload_bytes = h.u32();
  const std::uint32_t stored_crc = h.u32();
  if (version != kSavedMapFormatVersion) {
    return fail(Error::version_mismatch, "format version " + std::to_string(version) +
                                             ", this build reads version " +
                                             std::to_string(kSavedMapFormatVersion));
  }
  const std::size_t have = bytes.size() - kHeaderBytes;
  if (have < payload_bytes) {
    return fail(Error::truncated, "header promises " + std::to_string(payload_bytes) +
                                      " payload bytes, file has " + std::to_string(have));
  }
  if (have > payload_bytes)
    return fail(Error::parse_error,
                std::to_string(have - payload_bytes) + " trailing bytes after the payload");
  const auto payload = bytes.subspan(kHeaderBytes);
  const std::uint32_t crc = crc32(payload);
  if (crc != stored_crc)
    return fail(Error::checksum_mismatch,
                "crc mismatch: stored " + hex(stored_crc) + ", computed " + hex(crc));

  Reader r(payload);
  SavedMap m;
  m.origin_x_m = r.f64();
  m.origin_y_m = r.f64();
  m.cell_m = f32(r);
  const std::uint32_t width = r.u32();
  const std::uint32_t height = r.u32();
  const std::size_t note_bytes = r.u16();
  m.note = r.str(note_bytes);
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the map's description");
  if (note_bytes > kMaxSavedMapNoteBytes) {
    return fail(Error::invalid_argument, "note of " + std::to_string(note_bytes) + " bytes, more than " +
                                             std::to_string(kMaxSavedMapNoteBytes));
  }
  // The grid's size is checked before its layers are allocated.
  if (width == 0 || height == 0 || width > kMaxSavedMapSide || height > kMaxSavedMapSide ||
      std::uint64_t{width} * height > kMaxSavedMapCells) {
    return fail(Error::invalid_argument, "grid " + std::to_string(width) + " x " + std::to_string(height) +
                                             " cells outside 1..65536 a side and " +
                                             std::to_string(kMaxSavedMapCells) + " cells");
  }
  const std::size_t cells = std::size_t{width} * height;
  if (r.remaining() != cells * kCellBytes) {
    return fail(Error::parse_error, "payload size does not match " + std::to_string(width) + " x " +
                                        std::to_string(height) + " cells (" + std::to_string(r.remaining()) +
                                        " bytes left, " + std::to_string(cells * kCellBytes) + " expected)");
  }
  m.resize(width, height);
  for (std::size_t i = 0; i < cells; ++i) {
    m.flags[i] = r.u8();
    m.elevation_m[i] = f32(r);
    m.variance_m2[i] = f32(r);
    for (float& p : m.probability[i]) p = f32(r);
  }
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the cells");
  if (auto c = check_saved_map(m); !c) return std::unexpected(c.error());
  return m;
}

}  // namespace footing::localisation
