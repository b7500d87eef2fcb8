// What a model must hold to be used, beyond a good checksum: a model written by a buggy
// tool has a valid CRC too. decode_model() applies check_model() to every file it reads,
// footing-train to what it is about to write, footingd to a model trained at start.
// Limits and the "too thin" rule: docs/intensity-model.md, "Model checks".
#pragma once

#include <cstdint>
#include <expected>

#include "footing/intensity/model.hpp"
#include "footing/intensity/model_codec.hpp"

namespace footing::intensity {

// The grid must lie within what a UTM-30LX can measure: its reported ranges are at most
// 60 m (the datasheet's 30 m is the guaranteed detection range), its resolution 1 mm.
inline constexpr double kMaxModelRangeM = 60.0;
inline constexpr double kMinBinM = 0.001;
// A fitted bin's parameters: finite, |value| <= kMaxParameter (intensities are 16-bit
// counts, their logarithms < 12), scales and shapes >= kMinScale (a float, which the
// classifier evaluates in, resolves intensities of ~10^4 only to ~10^-3), ks in [0, 1].
inline constexpr double kMaxParameter = 1e9;
inline constexpr double kMinScale = 1e-6;
// "Too thin to classify": every material needs a fitted bin, and at least this share of
// its own training readings must lie in its fitted bins (n_own of valid bins over n_own
// of all bins). Readings land where the robot looks, so this is about the share of the
// material's points the model can label at all.
inline constexpr double kMinFittedReadingShare = 0.5;

// Why a fitted (valid) bin cannot be a real fit, or nullptr when it can. The trainer
// leaves such a bin unfitted, so it never writes what the loader refuses.
[[nodiscard]] const char* implausible_bin(const BinModel& bin, const IntensityModel& model) noexcept;

// The grid (range_lo_m, bin_m, bin_count, min_per_bin), or an invalid_argument naming the field.
[[nodiscard]] Detailed<void> check_grid(const IntensityModel& model);

// The whole model: the grid, materials (1..kMaxMaterials, distinct non-empty names, one
// bin per grid bin), every fitted bin, and the "too thin" rule. invalid_argument with a
// message naming the material, bin and field.
[[nodiscard]] Detailed<void> check_model(const IntensityModel& model);

}  // namespace footing::intensity
