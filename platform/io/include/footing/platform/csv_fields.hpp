// One line of the project's plain CSV tables (the bench's feature files: no quoting, a
// comma separates fields, spaces, tabs and a CR around a field are not part of it), split
// into views of the line. Shared by the tools that read those tables
// (footing-train-obstacles' feature table, footing-object-forest).
#pragma once

#include <string_view>
#include <vector>

namespace footing::platform {

[[nodiscard]] inline std::string_view trim_field(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Replaces out with the line's trimmed fields (one empty field for an empty line).
inline void split_csv_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim_field(
        line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

}  // namespace footing::platform
