// Obstacle feature files as a table (feature_table.hpp).
#include "feature_table.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "footing/platform/csv_fields.hpp"
#include "footing/platform/read_file.hpp"

namespace footing::obstacles::tools {
namespace {

constexpr std::string_view kVersionLine = "# footing obstacle features, version 1";

using platform::split_csv_fields;
using platform::trim_field;

bool to_float(std::string_view s, float& v) {
  if (s == "nan" || s == "NaN" || s == "-nan") {
    v = std::numeric_limits<float>::quiet_NaN();
    return true;
  }
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

template <typename I>
bool to_int(std::string_view s, I& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

Detailed<void> parse_feature_table(std::string_view text, FeatureTable& table) {
  std::vector<std::string_view> fields;
  std::size_t line_no = 0;
  bool have_version = false, have_header = false;
  std::size_t columns = 0;
  std::size_t c_scenario = 0, c_sweep = 0, c_point = 0, c_kind = 0, c_object = 0, c_height = 0;
  std::array<std::size_t, kFeatureCount> c_f{};
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    ++line_no;
    const std::string at = std::to_string(line_no) + ": ";
    const std::string_view line = trim_field(raw);
    if (line.empty()) {
      ++table.blank_lines;
      continue;
    }
    if (!have_version) {
      if (line != kVersionLine) {
        return fail(line.starts_with("# footing obstacle features") ? Error::version_mismatch : Error::parse_error,
                    at + "expected the version line '" + std::string(kVersionLine) + "', found '" + std::string(line) + "'");
      }
      have_version = true;
      continue;
    }
    split_csv_fields(line, fields);
    if (!have_header) {
      const auto find = [&](std::string_view name, std::size_t& c) {
        for (std::size_t i = 0; i < fields.size(); ++i) {
          if (fields[i] == name) {
            c = i;
            return true;
          }
        }
        return false;
      };
      for (const std::string_view name : {"scenario", "sweep", "point", "kind", "object", "height_m"}) {
        std::size_t c = 0;
        if (!find(name, c)) return fail(Error::parse_error, at + "header has no column '" + std::string(name) + "'");
      }
      find("scenario", c_scenario);
      find("sweep", c_sweep);
      find("point", c_point);
      find("kind", c_kind);
      find("object", c_object);
      find("height_m", c_height);
      for (std::size_t f = 0; f < kFeatureCount; ++f) {
        const std::string name = "f" + std::to_string(f + 1);
        if (!find(name, c_f[f])) return fail(Error::parse_error, at + "header has no column '" + name + "'");
      }
      columns = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != columns) {
      return fail(Error::parse_error, at + std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns));
    }
    FeatureRow row;
    const std::string_view scenario = fields[c_scenario];
    if (scenario.empty()) return fail(Error::parse_error, at + "field 'scenario' is empty");
    std::size_t s = 0;
    while (s < table.scenarios.size() && table.scenarios[s] != scenario) ++s;
    if (s == table.scenarios.size()) table.scenarios.emplace_back(scenario);
    row.scenario = static_cast<std::uint32_t>(s);
    const auto bad = [&](std::string_view name, std::string_view value) {
      return fail(Error::parse_error, at + "field '" + std::string(name) + "': '" + std::string(value) + "' is not valid");
    };
    if (!to_int(fields[c_sweep], row.sweep)) return bad("sweep", fields[c_sweep]);
    if (!to_int(fields[c_point], row.point)) return bad("point", fields[c_point]);
    if (!to_int(fields[c_object], row.object)) return bad("object", fields[c_object]);
    const std::string_view kind = fields[c_kind];
    if (kind == "ground") {
      row.kind = ObstacleKind::ground;
    } else if (kind == "soft") {
      row.kind = ObstacleKind::soft;
    } else if (kind == "hard") {
      row.kind = ObstacleKind::hard;
    } else {
      return fail(Error::parse_error, at + "field 'kind': '" + std::string(kind) + "' is not ground, soft or hard");
    }
    if (!to_float(fields[c_height], row.height_m) || std::isnan(row.height_m)) return bad("height_m", fields[c_height]);
    for (std::size_t f = 0; f < kFeatureCount; ++f) {
      if (!to_float(fields[c_f[f]], row.f[f])) return bad("f" + std::to_string(f + 1), fields[c_f[f]]);
    }
    table.rows.push_back(row);
  }
  if (!have_version) return fail(Error::parse_error, "empty file (no version line)");
  if (!have_header) return fail(Error::parse_error, "no header line after the version line");
  return {};
}

Detailed<void> load_feature_table(const std::string& path, FeatureTable& table) {
  auto text = platform::read_file(path);
  if (!text) return std::unexpected(text.error());
  if (auto p = parse_feature_table(*text, table); !p) return std::unexpected(prefixed(path, p.error()));
  return {};
}

Detailed<std::vector<Feature>> parse_feature_list(std::string_view list) {
  std::vector<Feature> out;
  std::vector<std::string_view> items;
  split_csv_fields(list, items);
  for (std::string_view item : items) {
    const std::string text(item);
    if (item.starts_with('f') || item.starts_with('F')) item.remove_prefix(1);
    unsigned n = 0;
    if (!to_int(item, n) || n < 1 || n > kFeatureCount) {
      return fail(Error::invalid_argument, "feature '" + text + "' is not f1..f23");
    }
    const auto f = static_cast<Feature>(n);
    for (const Feature g : out) {
      if (g == f) return fail(Error::invalid_argument, "feature '" + text + "' listed twice");
    }
    out.push_back(f);
  }
  if (out.empty()) return fail(Error::invalid_argument, "no feature listed");
  return out;
}

std::string feature_list(const std::vector<Feature>& features) {
  std::string s;
  for (const Feature f : features) s += (s.empty() ? "f" : ",f") + std::to_string(static_cast<int>(f));
  return s;
}

}  // namespace footing::obstacles::tools
