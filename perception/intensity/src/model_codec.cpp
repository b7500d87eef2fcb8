// Model file encoding. Layout in docs/file-formats.md ("Intensity model"); every field is
// stored little-endian with Boost.Endian's endian_store/endian_load (explicit byte order, no
// alignment needed), so the file is the same on every target whatever its own byte order.
#include "footing/intensity/model_codec.hpp"

#include "footing/core/framed_file.hpp"
#include "footing/intensity/model_check.hpp"

#include <bit>
#include <cmath>
#include <string_view>

#include "footing/core/le_bytes.hpp"

namespace footing::intensity {
namespace {

constexpr FileFrame kFrame{{'F', 'T', 'I', 'M'}, kModelFormatVersion, "an intensity model"};  // framed_file.hpp
constexpr std::size_t kBinRecordBytes = 52;

using le_bytes::Reader;
using le_bytes::Writer;

std::unexpected<DetailedError> refuse(Error code, std::string message) {
  return fail(code, std::move(message));
}

}  // namespace

std::vector<std::uint8_t> encode_model(const IntensityModel& model) {
  std::vector<std::uint8_t> payload;
  Writer w(payload);
  w.f64(model.range_lo_m);
  w.f64(model.bin_m);
  w.u32(model.bin_count);
  w.u32(model.min_per_bin);
  w.u32(model.max_borrow_bins);
  w.u32(static_cast<std::uint32_t>(model.materials.size()));
  for (const MaterialModel& m : model.materials) {
    w.u16(static_cast<std::uint16_t>(m.name.size()));
    w.bytes(m.name);
    w.u8(static_cast<std::uint8_t>(m.terrain));
  }
  for (const MaterialModel& m : model.materials) {
    for (const BinModel& b : m.bins) {
      w.u32(b.n_own);
      w.u32(b.n_fit);
      w.u16(b.borrow_bins);
      w.u8(b.valid ? 1 : 0);
      w.u8(static_cast<std::uint8_t>(b.dist.family));
      w.f64(b.mean);
      w.f64(b.stddev);
      w.f64(b.dist.p1);
      w.f64(b.dist.p2);
      w.f64(b.ks);
    }
  }
  return frame_file(kFrame, payload);
}

Detailed<IntensityModel> decode_model(std::span<const std::uint8_t> bytes) {
  auto framed = unframe_file(kFrame, bytes);
  if (!framed) return std::unexpected(framed.error());
  const auto payload = *framed;

  Reader r(payload);
  IntensityModel model;
  model.range_lo_m = r.f64();
  model.bin_m = r.f64();
  model.bin_count = r.u32();
  model.min_per_bin = r.u32();
  model.max_borrow_bins = r.u32();
  const std::uint32_t materials = r.u32();
  if (!r.ok()) return refuse(Error::truncated, "payload ends inside the grid description");
  if (auto g = check_grid(model); !g) return std::unexpected(g.error());
  if (materials == 0 || materials > kMaxMaterials) {
    return refuse(Error::invalid_argument, "material count " + std::to_string(materials) + " outside 1.." + std::to_string(kMaxMaterials));
  }
  model.materials.resize(materials);
  for (MaterialModel& m : model.materials) {
    const std::uint16_t len = r.u16();
    m.name = r.str(len);
    const std::uint8_t terrain = r.u8();
    if (!r.ok()) return refuse(Error::truncated, "payload ends inside the material names");
    if (m.name.empty()) return refuse(Error::parse_error, "empty material name");
    if (terrain >= kTerrainClassCount) return refuse(Error::invalid_argument, "material " + m.name + ": bad terrain class " + std::to_string(terrain));
    m.terrain = static_cast<TerrainClass>(terrain);
  }
  if (r.remaining() != static_cast<std::size_t>(materials) * model.bin_count * kBinRecordBytes) {
    return refuse(Error::parse_error, "payload size does not match " + std::to_string(materials) + " materials x " +
                                          std::to_string(model.bin_count) + " bins");
  }
  for (MaterialModel& m : model.materials) {
    m.bins.resize(model.bin_count);
    for (std::uint32_t i = 0; i < model.bin_count; ++i) {
      BinModel& b = m.bins[i];
      b.n_own = r.u32();
      b.n_fit = r.u32();
      b.borrow_bins = r.u16();
      const std::uint8_t flags = r.u8();
      const std::uint8_t family = r.u8();
      b.mean = r.f64();
      b.stddev = r.f64();
      b.dist.p1 = r.f64();
      b.dist.p2 = r.f64();
      b.ks = r.f64();
      b.valid = (flags & 1U) != 0;
      const std::string where = "material " + m.name + " bin " + std::to_string(i) + ": ";
      if (flags > 1U) return refuse(Error::parse_error, where + "unknown flags " + std::to_string(flags));
      if (family > static_cast<std::uint8_t>(Family::logistic)) {
        return refuse(Error::invalid_argument, where + "unknown family " + std::to_string(family));
      }
      b.dist.family = static_cast<Family>(family);
    }
  }
  // A good CRC says the bytes are as written, not that the writer was right.
  if (auto c = check_model(model); !c) return std::unexpected(c.error());
  return model;
}

}  // namespace footing::intensity
