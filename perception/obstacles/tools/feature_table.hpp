// The bench's obstacle feature files (footing-bench --obstacle-features; docs/file-formats.md,
// "Obstacle features CSV") as a table: parse is pure (text in), load reads the file.
// Tool code: allocates, not real-time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/detailed_error.hpp"
#include "footing/obstacles/obstacle_model.hpp"
#include "footing/obstacles/point_features.hpp"

namespace footing::obstacles::tools {

struct FeatureRow {
  std::uint32_t scenario = 0;  // index into FeatureTable::scenarios
  std::int64_t sweep = 0;
  std::uint32_t point = 0;
  ObstacleKind kind = ObstacleKind::ground;
  std::int32_t object = -1;
  float height_m = 0.0F;
  std::array<float, kFeatureCount> f{};  // f1..f23 at [0..22]; NaN where the file says nan
};

struct FeatureTable {
  std::vector<std::string> scenarios;
  std::vector<FeatureRow> rows;
  std::size_t blank_lines = 0;

  // The value of feature f of row r.
  [[nodiscard]] float value(std::size_t r, Feature f) const noexcept { return rows[r].f[feature_index(f)]; }
};

// Appends the rows of one file's text to `table`. Refuses (parse_error / version_mismatch,
// "LINE: field 'f12': 'abc' is not a number") another version line, a header without the
// required columns, a row with the wrong field count, an unknown kind, a bad number.
// Columns are found by name; other columns are ignored.
Detailed<void> parse_feature_table(std::string_view text, FeatureTable& table);

// Reads `path` and appends its rows; the error names the file ("a.csv:12: ...").
Detailed<void> load_feature_table(const std::string& path, FeatureTable& table);

// "f10,f15,f18" or "10,15,18" -> the features; invalid_argument naming the bad item.
Detailed<std::vector<Feature>> parse_feature_list(std::string_view list);
std::string feature_list(const std::vector<Feature>& features);

}  // namespace footing::obstacles::tools
