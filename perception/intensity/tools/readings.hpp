// Loads a readings CSV (docs/file-formats.md, "Intensity readings CSV") into columns.
// Errors name the file, the line and the field. Blank lines are skipped and counted;
// nothing else is dropped.
#pragma once

#include <cstdint>
#include <expected>
#include <string>
#include <vector>

namespace footing::intensity::tools {

struct ColumnSpec {
  std::string range = "range_m";
  std::string intensity = "intensity";
  std::string material = "material";
  std::string incidence = "incidence_rad";
  std::string segment;             // empty: no segment column
  bool require_material = true;
};

struct ReadingsTable {
  std::vector<std::string> header;
  std::vector<float> range_m;
  std::vector<float> intensity;
  bool has_material = false;
  std::vector<std::uint16_t> material;      // index into material_names
  std::vector<std::string> material_names;  // in order of first appearance
  bool has_incidence = false;
  std::vector<float> incidence_rad;
  bool has_segment = false;
  std::vector<std::uint32_t> segment;       // index into segment_names
  std::vector<std::string> segment_names;
  std::vector<std::size_t> line_of_row;     // 1-based line of each row (for messages)
  std::size_t blank_lines = 0;
  [[nodiscard]] std::size_t rows() const noexcept { return range_m.size(); }
};

// Reads the whole file (streamed in chunks; a progress bar on a terminal). Refuses: a
// missing file or column, a line with the wrong number of fields, a field that is not a
// number, a NaN, infinite or negative range, a non-finite intensity or incidence, an empty
// material or segment name, more than 65535 materials, and a file with no readings.
std::expected<ReadingsTable, std::string> load_readings(const std::string& path, const ColumnSpec& spec);

}  // namespace footing::intensity::tools
