// Route run files (run_files.hpp; docs/file-formats.md, "Route run files").
#include "run_files.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "footing/platform/csv_fields.hpp"
#include "footing/platform/read_file.hpp"

namespace footing::bench::localisation_protocol {
namespace {

bool to_double(std::string_view s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

constexpr std::size_t kFieldCount = std::size(kObservationFields);

std::string observations_header() {
  std::string h;
  for (const char* f : kObservationFields) {
    if (!h.empty()) h += ',';
    h += f;
  }
  return h;
}

}  // namespace

Detailed<void> write_run(const std::string& stem, const hil::LocalisationCapture& capture) {
  const std::vector<std::uint8_t> bytes = localisation::encode_saved_map(capture.route_map);
  {
    std::ofstream f(stem + ".ftlm", std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) return fail(Error::io_error, stem + ".ftlm: cannot write");
  }
  std::ofstream f(stem + "_observations.csv");
  f << observations_header() << '\n';
  char line[320];
  for (std::size_t k = 0; k < capture.observations.size(); ++k) {
    const hil::CapturedObservation& o = capture.observations[k];
    const Eigen::Vector3f t = o.world_from_robot.translation();
    const float yaw = localisation::yaw_of(o.world_from_robot);
    for (const localisation::ObservedCell& c : o.cells) {
      // %.9g: a float's value exactly.
      std::snprintf(line, sizeof line, "%zu,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", k,
                    o.t_s, double(t.x()), double(t.y()), double(t.z()), double(yaw), double(c.x_m),
                    double(c.y_m), double(c.height_m), double(c.probability[0]), double(c.probability[1]),
                    double(c.probability[2]), double(c.probability[3]));
      f << line;
    }
  }
  if (!f) return fail(Error::io_error, stem + "_observations.csv: cannot write");
  return {};
}

Detailed<void> read_run(const std::string& stem, hil::LocalisationCapture& capture) {
  auto bytes = platform::read_file(stem + ".ftlm", std::uintmax_t{256} << 20U);
  if (!bytes) return std::unexpected(bytes.error());
  auto map = localisation::decode_saved_map(platform::as_bytes(*bytes));
  if (!map) return std::unexpected(prefixed(stem + ".ftlm", map.error()));
  capture.route_map = std::move(*map);

  const std::string path = stem + "_observations.csv";
  auto text = platform::read_file(path, kMaxObservationsBytes);
  if (!text) return std::unexpected(text.error());
  capture.observations.clear();
  std::string_view rest = *text;
  std::vector<std::string_view> fields;
  std::size_t line_no = 0;
  std::int64_t current = -1;
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (line_no == 1) {
      if (platform::trim_field(line) != observations_header()) {
        return fail(Error::parse_error,
                    where + "not the observations header (" + observations_header() + ")");
      }
      continue;
    }
    if (platform::trim_field(line).empty()) continue;
    platform::split_csv_fields(line, fields);
    if (fields.size() != kFieldCount) {
      return fail(Error::parse_error,
                  where + std::to_string(fields.size()) + " fields, expected " + std::to_string(kFieldCount));
    }
    double v[kFieldCount];
    for (std::size_t i = 0; i < kFieldCount; ++i) {
      // height_m is NaN where the cell has no height; every other field is finite.
      if (!to_double(fields[i], v[i]) || (!std::isfinite(v[i]) && i != 8) || std::isinf(v[i])) {
        return fail(Error::parse_error, where + kObservationFields[i] + ": '" + std::string(fields[i]) +
                                            "' is not a finite number");
      }
    }
    const auto index = static_cast<std::int64_t>(v[0]);
    if (double(index) != v[0] || (index != current && index != current + 1)) {
      return fail(Error::parse_error, where + "observation: " + std::string(fields[0]) + " does not follow " +
                                          std::to_string(current));
    }
    if (index != current) {
      hil::CapturedObservation o;
      o.t_s = v[1];
      o.world_from_robot = Eigen::Translation3f(float(v[2]), float(v[3]), float(v[4])) *
                           Eigen::AngleAxisf(float(v[5]), Eigen::Vector3f::UnitZ());
      capture.observations.push_back(std::move(o));
      current = index;
    } else if (v[1] != capture.observations.back().t_s) {
      return fail(Error::parse_error, where + "t_s: differs from the observation's first row");
    }
    localisation::ObservedCell c;
    c.x_m = float(v[6]);
    c.y_m = float(v[7]);
    c.height_m = float(v[8]);
    c.probability = {float(v[9]), float(v[10]), float(v[11]), float(v[12])};
    capture.observations.back().cells.push_back(c);
  }
  if (line_no == 0) return fail(Error::parse_error, path + ": empty (no header)");
  return {};
}

}  // namespace footing::bench::localisation_protocol
