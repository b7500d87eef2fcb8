// The saved map's file encoding (saved_map.hpp; layout in docs/file-formats.md, "Saved map
// file"). Every field little-endian through le_bytes (Boost.Endian), the CRC Boost's
// crc_32_type, as the obstacle model's file. A float32 is written as the u32 of its bits.
#include <bit>

#include "footing/core/framed_file.hpp"
#include "footing/core/le_bytes.hpp"
#include "footing/localisation/saved_map.hpp"

namespace footing::localisation {
namespace {

constexpr FileFrame kFrame{{'F', 'T', 'L', 'M'}, kSavedMapFormatVersion, "a saved map"};  // framed_file.hpp
// origin x, origin y (f64), cell size (f32), width, height (u32), note length (u16).
constexpr std::size_t kFixedPayloadBytes = 8 + 8 + 4 + 4 + 4 + 2;
constexpr std::size_t kCellBytes = 1 + 4 + 4 + 4 * 4;  // flags, elevation, variance, 4 probabilities

using le_bytes::Reader;
using le_bytes::Writer;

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
  return frame_file(kFrame, payload);
}

Detailed<SavedMap> decode_saved_map(std::span<const std::uint8_t> bytes) {
  auto framed = unframe_file(kFrame, bytes);
  if (!framed) return std::unexpected(framed.error());
  const auto payload = *framed;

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
