// A map saved from one run for localising in another (issue 19; seed 003, chapter 6.5): a
// fixed grid in that run's odometry frame (the "map frame") with, per cell, the terrain
// map's elevation and its variance, the terrain-class probabilities (grass, sand,
// concrete, metal) and whether each was observed. Built from the terrain map's window
// (saved_map_from_terrain_map) or by hand; stored as bytes by encode_saved_map() /
// decode_saved_map() (docs/file-formats.md, "Saved map file"). Pure: bytes in, bytes out,
// the caller does the file I/O. Not real-time (allocates). Objects are not in it yet.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"

namespace footing::mapping {
class TerrainMap;
}

namespace footing::localisation {

inline constexpr std::uint32_t kSavedMapFormatVersion = 1;
// 2^22 cells: 82 m x 82 m at the terrain map's 4 cm (about 100 MB in memory); a file that
// claims more is refused before anything is allocated.
inline constexpr std::uint64_t kMaxSavedMapCells = std::uint64_t{1} << 22;
inline constexpr std::uint32_t kMaxSavedMapSide = 65536;
inline constexpr std::size_t kMaxSavedMapNoteBytes = 4096;
inline constexpr float kMinSavedMapCellM = 0.005F;
inline constexpr float kMaxSavedMapCellM = 10.0F;
inline constexpr double kMaxSavedMapOriginM = 1e6;  // |origin| in the map frame
inline constexpr float kMaxSavedMapElevationM = 1e4F;

// Per-cell flags.
inline constexpr std::uint8_t kCellObserved = 1;  // elevation and variance are valid
inline constexpr std::uint8_t kCellLabelled = 2;  // probability is valid (sums to 1)
inline constexpr std::uint8_t kCellFlagMask = kCellObserved | kCellLabelled;

struct SavedMap {
  // Cell (ix, iy) covers [origin + i * cell_m, origin + (i + 1) * cell_m) on each axis of
  // the map frame; layers are row-major, index iy * width + ix.
  double origin_x_m = 0.0, origin_y_m = 0.0;
  float cell_m = 0.04F;
  std::uint32_t width = 0, height = 0;
  std::vector<float> elevation_m;                 // 0 where not observed
  std::vector<float> variance_m2;                 // 0 where not observed
  std::vector<std::array<float, 4>> probability;  // grass/sand/concrete/metal; zeros where not labelled
  std::vector<std::uint8_t> flags;                // kCellObserved | kCellLabelled
  std::string note;                               // free text (where and when), <= 4,096 bytes

  [[nodiscard]] std::size_t cells() const noexcept { return std::size_t{width} * height; }
  [[nodiscard]] std::size_t index(std::uint32_t ix, std::uint32_t iy) const noexcept {
    return std::size_t{iy} * width + ix;
  }
  // The cell holding a point of the map frame; nullopt outside the grid.
  [[nodiscard]] std::optional<std::size_t> cell_at(double x_m, double y_m) const noexcept {
    const double fx = std::floor((x_m - origin_x_m) / double(cell_m)),
                 fy = std::floor((y_m - origin_y_m) / double(cell_m));
    if (!(fx >= 0.0 && fy >= 0.0 && fx < double(width) && fy < double(height))) return std::nullopt;
    return index(static_cast<std::uint32_t>(fx), static_cast<std::uint32_t>(fy));
  }
  // Allocates every layer for width x height cells, all unobserved and unlabelled.
  void resize(std::uint32_t w, std::uint32_t h);
};

// The map's content is usable: 1..65536 cells a side and at most kMaxSavedMapCells, a
// finite cell size in [0.005, 10] m, a finite origin within 1e6 m, one entry per cell in
// every layer, flags without unknown bits, observed cells with a finite elevation within
// 1e4 m and a finite variance >= 0, labelled cells with probabilities in [0, 1] summing to
// 1 (within 1e-3), and zeros in the layers a cell's flags say are not valid (one canonical
// form: equal maps are equal bytes). invalid_argument, naming the cell and field.
[[nodiscard]] Detailed<void> check_saved_map(const SavedMap& map);

// The terrain map's current window as a SavedMap (the same cells, cell size and frame):
// elevation and variance of the observed cells (variance as at(now_ns) reads it, with the
// growth for the distance walked); the class probabilities are the recomputed ones after
// the CRF where the terrain map has them, else the faded Dirichlet evidence plus its prior,
// normalised, where there is any evidence; neither: unlabelled. Allocates the layers.
[[nodiscard]] SavedMap saved_map_from_terrain_map(const mapping::TerrainMap& map, Nanoseconds now_ns);

// The map as a file: magic FTLM, version, payload size, CRC-32 of the payload, then the
// payload (docs/file-formats.md, "Saved map file"). The map should pass check_saved_map();
// encode does not check.
[[nodiscard]] std::vector<std::uint8_t> encode_saved_map(const SavedMap& map);

// Refuses with a message (the caller puts the file's name in front) and a code: truncated
// (shorter than the header or its payload size, or the payload ends early), parse_error
// (another magic, trailing bytes, a payload size that does not match the grid),
// version_mismatch, checksum_mismatch (a corrupted byte), invalid_argument (whatever
// check_saved_map() refuses, and a grid larger than the limits, refused before the layers
// are allocated: a good CRC says the bytes are as written, not that the writer was right).
[[nodiscard]] Detailed<SavedMap> decode_saved_map(std::span<const std::uint8_t> bytes);

}  // namespace footing::localisation
