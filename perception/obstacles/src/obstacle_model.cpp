// The obstacle model's checks and its file encoding (obstacle_model.hpp; layout in
// docs/file-formats.md, "Obstacle model file"). Every field little-endian through
// Boost.Endian, the CRC Boost's crc_32_type: the same care as the intensity model's file.
#include "footing/obstacles/obstacle_model.hpp"

#include <bit>
#include <cmath>

#include "footing/core/framed_file.hpp"
#include "footing/core/le_bytes.hpp"

namespace footing::obstacles {
namespace {

constexpr FileFrame kFrame{{'F', 'T', 'O', 'B'}, kObstacleModelFormatVersion, "an obstacle model"};  // framed_file.hpp
constexpr std::size_t kMaxNoteBytes = 4096;

using le_bytes::Reader;
using le_bytes::Writer;

std::unexpected<DetailedError> invalid(std::string message) { return fail(Error::invalid_argument, std::move(message)); }

std::size_t pairs(std::size_t k) { return k * (k - 1) / 2; }

}  // namespace

Detailed<void> check_obstacle_model(const ObstacleModel& m) {
  const std::size_t d = m.features.size();
  const std::size_t k = m.classes.size();
  if (m.kernel != KernelKind::linear && m.kernel != KernelKind::rbf) {
    return invalid("unknown kernel " + std::to_string(static_cast<int>(m.kernel)));
  }
  if (m.kernel == KernelKind::rbf && !(std::isfinite(m.gamma) && m.gamma > 0.0)) {
    return invalid("rbf gamma " + std::to_string(m.gamma) + " must be finite and > 0");
  }
  if (m.kernel == KernelKind::linear && m.gamma != 0.0) return invalid("linear kernel with gamma " + std::to_string(m.gamma) + " (must be 0)");
  if (!(std::isfinite(m.cost) && m.cost > 0.0)) return invalid("cost C " + std::to_string(m.cost) + " must be finite and > 0");
  if (d == 0 || d > kFeatureCount) return invalid("feature count " + std::to_string(d) + " outside 1.." + std::to_string(kFeatureCount));
  for (std::size_t j = 0; j < d; ++j) {
    const auto f = static_cast<std::size_t>(m.features[j]);
    const std::string where = "feature " + std::to_string(j) + " (f" + std::to_string(f) + "): ";
    if (f < 1 || f > kFeatureCount) return invalid("feature " + std::to_string(j) + ": number " + std::to_string(f) + " outside 1..23");
    for (std::size_t i = 0; i < j; ++i) {
      if (m.features[i] == m.features[j]) return invalid(where + "listed twice");
    }
  }
  if (m.offset.size() != d || m.scale.size() != d) return invalid("scaling has not one offset and one scale per feature");
  for (std::size_t j = 0; j < d; ++j) {
    const std::string where = "feature " + std::to_string(j) + " (f" + std::to_string(static_cast<int>(m.features[j])) + "): ";
    if (!std::isfinite(m.offset[j])) return invalid(where + "offset is not finite");
    if (!(std::isfinite(m.scale[j]) && m.scale[j] > 0.0)) return invalid(where + "scale " + std::to_string(m.scale[j]) + " must be finite and > 0");
  }
  if (k < 2 || k > kMaxObstacleClasses) return invalid("class count " + std::to_string(k) + " outside 2.." + std::to_string(kMaxObstacleClasses));
  for (std::size_t c = 0; c < k; ++c) {
    if (static_cast<std::uint8_t>(m.classes[c]) > static_cast<std::uint8_t>(ObstacleKind::hard)) {
      return invalid("class " + std::to_string(c) + ": kind " + std::to_string(static_cast<int>(m.classes[c])) + " is not ground, soft or hard");
    }
    for (std::size_t i = 0; i < c; ++i) {
      if (m.classes[i] == m.classes[c]) return invalid("class " + std::string(to_string(m.classes[c])) + " listed twice");
    }
  }
  if (m.sv_per_class.size() != k) return invalid("support vector counts: " + std::to_string(m.sv_per_class.size()) + " for " + std::to_string(k) + " classes");
  std::size_t l = 0;
  for (std::size_t c = 0; c < k; ++c) {
    if (m.sv_per_class[c] == 0) return invalid("class " + std::string(to_string(m.classes[c])) + " has no support vector");
    l += m.sv_per_class[c];
  }
  if (l > kMaxSupportVectors) return invalid(std::to_string(l) + " support vectors, more than " + std::to_string(kMaxSupportVectors));
  if (m.support_vectors.size() != l * d) return invalid("support vectors: " + std::to_string(m.support_vectors.size()) + " values, expected " + std::to_string(l) + " x " + std::to_string(d));
  if (m.coefficients.size() != (k - 1) * l) return invalid("coefficients: " + std::to_string(m.coefficients.size()) + " values, expected " + std::to_string(k - 1) + " x " + std::to_string(l));
  if (m.rho.size() != pairs(k)) return invalid("rho: " + std::to_string(m.rho.size()) + " values, expected " + std::to_string(pairs(k)));
  for (std::size_t i = 0; i < m.support_vectors.size(); ++i) {
    if (!std::isfinite(m.support_vectors[i])) return invalid("support vector " + std::to_string(i / d) + " feature " + std::to_string(i % d) + " is not finite");
  }
  for (std::size_t i = 0; i < m.coefficients.size(); ++i) {
    if (!std::isfinite(m.coefficients[i])) return invalid("coefficient " + std::to_string(i % l) + " of row " + std::to_string(i / l) + " is not finite");
  }
  for (std::size_t p = 0; p < m.rho.size(); ++p) {
    if (!std::isfinite(m.rho[p])) return invalid("rho " + std::to_string(p) + " is not finite");
  }
  if (m.note.size() > kMaxNoteBytes) return invalid("note of " + std::to_string(m.note.size()) + " bytes, more than " + std::to_string(kMaxNoteBytes));
  return {};
}

std::vector<std::uint8_t> encode_obstacle_model(const ObstacleModel& m) {
  std::vector<std::uint8_t> payload;
  Writer w(payload);
  w.u8(static_cast<std::uint8_t>(m.kernel));
  w.u8(static_cast<std::uint8_t>(m.classes.size()));
  w.u8(static_cast<std::uint8_t>(m.features.size()));
  w.u8(0);  // reserved
  w.f64(m.gamma);
  w.f64(m.cost);
  w.u32(static_cast<std::uint32_t>(m.sv_count()));
  w.u32(m.training_rows);
  w.u32(m.seed);
  w.f64(m.cv_accuracy);
  w.u16(static_cast<std::uint16_t>(m.note.size()));
  w.bytes(m.note);
  for (const ObstacleKind c : m.classes) w.u8(static_cast<std::uint8_t>(c));
  for (const std::uint32_t n : m.sv_per_class) w.u32(n);
  for (const Feature f : m.features) w.u8(static_cast<std::uint8_t>(f));
  for (const double v : m.offset) w.f64(v);
  for (const double v : m.scale) w.f64(v);
  for (const double v : m.support_vectors) w.f64(v);
  for (const double v : m.coefficients) w.f64(v);
  for (const double v : m.rho) w.f64(v);
  return frame_file(kFrame, payload);
}

Detailed<ObstacleModel> decode_obstacle_model(std::span<const std::uint8_t> bytes) {
  auto framed = unframe_file(kFrame, bytes);
  if (!framed) return std::unexpected(framed.error());
  const auto payload = *framed;

  Reader r(payload);
  ObstacleModel m;
  const std::uint8_t kernel = r.u8();
  const std::size_t k = r.u8();
  const std::size_t d = r.u8();
  const std::uint8_t reserved = r.u8();
  m.gamma = r.f64();
  m.cost = r.f64();
  const std::size_t l = r.u32();
  m.training_rows = r.u32();
  m.seed = r.u32();
  m.cv_accuracy = r.f64();
  const std::size_t note_bytes = r.u16();
  m.note = r.str(note_bytes);
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the model's description");
  if (kernel != static_cast<std::uint8_t>(KernelKind::linear) && kernel != static_cast<std::uint8_t>(KernelKind::rbf)) {
    return invalid("unknown kernel " + std::to_string(kernel) + " (0 linear, 2 rbf)");
  }
  m.kernel = static_cast<KernelKind>(kernel);
  if (reserved != 0) return fail(Error::parse_error, "reserved byte is " + std::to_string(reserved) + ", not 0");
  if (k < 2 || k > kMaxObstacleClasses) return invalid("class count " + std::to_string(k) + " outside 2.." + std::to_string(kMaxObstacleClasses));
  if (d == 0 || d > kFeatureCount) return invalid("feature count " + std::to_string(d) + " outside 1.." + std::to_string(kFeatureCount));
  if (l == 0 || l > kMaxSupportVectors) return invalid("support vector count " + std::to_string(l) + " outside 1.." + std::to_string(kMaxSupportVectors));
  // Everything after the note has a size fixed by k, d and l: check it before reading.
  const std::size_t rest = k * (1 + 4) + d * (1 + 8 + 8) + 8 * (l * d + (k - 1) * l + pairs(k));
  if (r.remaining() != rest) {
    return fail(Error::parse_error, "payload size does not match " + std::to_string(k) + " classes, " + std::to_string(d) +
                                        " features and " + std::to_string(l) + " support vectors (" +
                                        std::to_string(r.remaining()) + " bytes left, " + std::to_string(rest) + " expected)");
  }
  for (std::size_t c = 0; c < k; ++c) {
    const std::uint8_t v = r.u8();
    if (v > static_cast<std::uint8_t>(ObstacleKind::hard)) return invalid("class " + std::to_string(c) + ": unknown kind " + std::to_string(v));
    m.classes.push_back(static_cast<ObstacleKind>(v));
  }
  for (std::size_t c = 0; c < k; ++c) m.sv_per_class.push_back(r.u32());
  for (std::size_t j = 0; j < d; ++j) {
    const std::uint8_t f = r.u8();
    if (f < 1 || f > kFeatureCount) return invalid("feature " + std::to_string(j) + ": number " + std::to_string(f) + " outside 1..23");
    m.features.push_back(static_cast<Feature>(f));
  }
  const auto doubles = [&r](std::vector<double>& v, std::size_t n) {
    v.resize(n);
    for (double& x : v) x = r.f64();
  };
  doubles(m.offset, d);
  doubles(m.scale, d);
  doubles(m.support_vectors, l * d);
  doubles(m.coefficients, (k - 1) * l);
  doubles(m.rho, pairs(k));
  if (!r.ok()) return fail(Error::truncated, "payload ends inside the model");
  if (auto c = check_obstacle_model(m); !c) return std::unexpected(c.error());
  return m;
}

}  // namespace footing::obstacles
