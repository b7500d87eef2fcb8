#include "readings.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <unordered_map>

#include "csv.hpp"
#include "progress.hpp"

namespace footing::intensity::tools {
namespace {

std::optional<std::size_t> column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

}  // namespace

std::expected<ReadingsTable, std::string> load_readings(const std::string& path, const ColumnSpec& spec) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return std::unexpected(path + ": cannot open for reading");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);

  ReadingsTable t;
  std::string error;
  std::optional<std::size_t> c_range, c_int, c_mat, c_inc, c_seg;
  std::unordered_map<std::string, std::uint16_t> materials;
  std::unordered_map<std::string, std::uint32_t> segments;
  bool have_header = false;

  const auto where = [&](std::size_t line) { return path + ":" + std::to_string(line) + ": "; };
  const auto number = [&](const CsvRow& row, std::size_t col, const std::string& name, float& out) {
    const std::string_view f = row.fields[col];
    const auto r = std::from_chars(f.data(), f.data() + f.size(), out);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size() || f.empty()) {
      error = where(row.line) + "field '" + name + "' is not a number: '" + std::string(f) + "'";
      return false;
    }
    return true;
  };

  const CsvParser::RowFn on_row = [&](const CsvRow& row) {
    if (row.fields.empty()) {
      ++t.blank_lines;
      return true;
    }
    if (!have_header) {
      for (const auto f : row.fields) t.header.emplace_back(f);
      have_header = true;
      c_range = column(t.header, spec.range);
      c_int = column(t.header, spec.intensity);
      c_mat = column(t.header, spec.material);
      c_inc = column(t.header, spec.incidence);
      if (!spec.segment.empty()) c_seg = column(t.header, spec.segment);
      for (const auto& [col, name] : {std::pair{c_range, spec.range}, std::pair{c_int, spec.intensity}}) {
        if (!col) {
          error = where(row.line) + "missing column '" + name + "' (header: " + joined(t.header) + ")";
          return false;
        }
      }
      if (spec.require_material && !c_mat) {
        error = where(row.line) + "missing column '" + spec.material + "' (header: " + joined(t.header) + ")";
        return false;
      }
      if (!spec.segment.empty() && !c_seg) {
        error = where(row.line) + "missing segment column '" + spec.segment + "' (header: " + joined(t.header) + ")";
        return false;
      }
      t.has_material = c_mat.has_value();
      t.has_incidence = c_inc.has_value();
      t.has_segment = c_seg.has_value();
      return true;
    }
    if (row.fields.size() != t.header.size()) {
      error = where(row.line) + "expected " + std::to_string(t.header.size()) + " fields, got " +
              std::to_string(row.fields.size());
      return false;
    }
    float range = 0.0F, value = 0.0F;
    if (!number(row, *c_range, spec.range, range) || !number(row, *c_int, spec.intensity, value)) return false;
    if (!std::isfinite(range) || range < 0.0F) {
      error = where(row.line) + "field '" + spec.range + "' must be a finite range >= 0, got '" +
              std::string(row.fields[*c_range]) + "'";
      return false;
    }
    if (!std::isfinite(value)) {
      error = where(row.line) + "field '" + spec.intensity + "' must be finite, got '" +
              std::string(row.fields[*c_int]) + "'";
      return false;
    }
    t.range_m.push_back(range);
    t.intensity.push_back(value);
    t.line_of_row.push_back(row.line);
    if (c_inc) {
      float inc = 0.0F;
      if (!number(row, *c_inc, spec.incidence, inc)) return false;
      if (!std::isfinite(inc)) {
        error = where(row.line) + "field '" + spec.incidence + "' must be finite";
        return false;
      }
      t.incidence_rad.push_back(inc);
    }
    if (c_mat) {
      const std::string name(row.fields[*c_mat]);
      if (name.empty()) {
        error = where(row.line) + "empty field '" + spec.material + "'";
        return false;
      }
      auto it = materials.find(name);
      if (it == materials.end()) {
        if (t.material_names.size() >= 65535) {
          error = where(row.line) + "more than 65535 materials";
          return false;
        }
        it = materials.emplace(name, static_cast<std::uint16_t>(t.material_names.size())).first;
        t.material_names.push_back(name);
      }
      t.material.push_back(it->second);
    }
    if (c_seg) {
      const std::string name(row.fields[*c_seg]);
      if (name.empty()) {
        error = where(row.line) + "empty field '" + spec.segment + "'";
        return false;
      }
      auto it = segments.find(name);
      if (it == segments.end()) {
        it = segments.emplace(name, static_cast<std::uint32_t>(t.segment_names.size())).first;
        t.segment_names.push_back(name);
      }
      t.segment.push_back(it->second);
    }
    return true;
  };

  CsvParser parser;
  ProgressBar bar("reading");
  std::vector<char> buf(1 << 20);
  std::size_t done = 0;
  while (true) {
    const std::size_t got = std::fread(buf.data(), 1, buf.size(), file.get());
    if (got == 0) break;
    done += got;
    if (!parser.feed(std::string_view(buf.data(), got), on_row)) return std::unexpected(error);
    if (!ec) bar.update(done, static_cast<std::size_t>(size));
  }
  if (std::ferror(file.get())) return std::unexpected(path + ": read error");
  if (!parser.finish(on_row)) return std::unexpected(error);
  bar.finish();
  if (!have_header) return std::unexpected(path + ": empty input (no header row)");
  if (t.rows() == 0) return std::unexpected(path + ": no readings after the header");
  return t;
}

}  // namespace footing::intensity::tools
