#include "footing/platform/camera_info_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "footing/platform/yaml_document.hpp"

namespace footing::geometry::tools {

namespace {

constexpr int kMaxImageSidePx = 8192;

std::unexpected<DetailedError> error_at(const std::string& source, const YAML::Mark& mark,
                                        const std::string& field, const std::string& what) {
  // yaml-cpp counts lines from 0; a missing node has no mark (line -1).
  const std::string where = mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "";
  return std::unexpected(DetailedError{Error::parse_error, source + where + ": " + field + ": " + what});
}

Detailed<std::vector<double>> matrix_data(const YAML::Node& root, const std::string& key,
                                          const std::string& source) {
  const YAML::Node m = root[key];
  if (!m) return error_at(source, root.Mark(), key, "missing");
  const YAML::Node data = m["data"];
  if (!data || !data.IsSequence()) return error_at(source, m.Mark(), key + ".data", "missing or not a list");
  std::vector<double> values;
  for (const auto& v : data) {
    try {
      values.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      return error_at(source, v.Mark(), key + ".data", "not a number: " + v.Scalar());
    }
  }
  return values;
}

// The ranges a real calibration falls in (docs/reliability.md, "camera_info"):
// focal lengths 0.05..50 times the image's larger side (a fisheye to a long telephoto),
// the principal point on the image, |k1|, |k2|, |k3| <= 10 and |p1|, |p2| <= 1.
struct IntrinsicsProblem {
  std::string field;
  std::string message;
  bool in_distortion = false;
};

std::optional<IntrinsicsProblem> check_intrinsics(const CameraIntrinsics& in) {
  char buf[160];
  const double side = std::max(in.width_px, in.height_px);
  const auto outside = [&](double v, double lo, double hi, const char* what, bool distortion) {
    if (std::isfinite(v) && v >= lo && v <= hi) return std::optional<IntrinsicsProblem>();
    std::snprintf(buf, sizeof buf, "%s %g is outside [%g, %g]", what, v, lo, hi);
    return std::optional<IntrinsicsProblem>(IntrinsicsProblem{
        distortion ? "distortion_coefficients.data" : "camera_matrix.data", buf, distortion});
  };
  for (auto p :
       {outside(in.fx_px, 0.05 * side, 50.0 * side, "fx", false),
        outside(in.fy_px, 0.05 * side, 50.0 * side, "fy", false),
        outside(in.cx_px, 0.0, in.width_px, "cx", false), outside(in.cy_px, 0.0, in.height_px, "cy", false),
        outside(in.distortion[0], -10.0, 10.0, "k1", true),
        outside(in.distortion[1], -10.0, 10.0, "k2", true), outside(in.distortion[2], -1.0, 1.0, "p1", true),
        outside(in.distortion[3], -1.0, 1.0, "p2", true),
        outside(in.distortion[4], -10.0, 10.0, "k3", true)}) {
    if (p) return p;
  }
  return std::nullopt;
}

Detailed<int> positive_int(const YAML::Node& root, const std::string& key, const std::string& source) {
  const YAML::Node n = root[key];
  if (!n) return error_at(source, root.Mark(), key, "missing");
  try {
    const int v = n.as<int>();
    if (v <= 0 || v > kMaxImageSidePx) {
      return error_at(source, n.Mark(), key,
                      "must be in [1, " + std::to_string(kMaxImageSidePx) + "], got " + n.Scalar());
    }
    return v;
  } catch (const YAML::Exception&) {
    return error_at(source, n.Mark(), key, "not an integer: " + n.Scalar());
  }
}

}  // namespace

namespace {
Detailed<CameraIntrinsics> parse_camera_info_document(std::string_view text, const std::string& source_name);
}  // namespace

Detailed<CameraIntrinsics> parse_camera_info(std::string_view text, const std::string& source_name) {
  // yaml-cpp throws on a walk that does not fit the document (operator[] on a scalar,
  // `camera_matrix: 5`: found by fuzz_camera_info); that is bad input, not a crash.
  try {
    return parse_camera_info_document(text, source_name);
  } catch (const YAML::Exception& e) {
    const std::string where =
        e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    return std::unexpected(DetailedError{Error::parse_error, source_name + where + ": " + e.msg});
  }
}

namespace {
Detailed<CameraIntrinsics> parse_camera_info_document(std::string_view text, const std::string& source_name) {
  std::string body(text);
  // cv::FileStorage writes a "%YAML:1.0" directive that yaml-cpp rejects; blank it out
  // (keeping the line so that line numbers stay right).
  if (body.rfind("%YAML:", 0) == 0) body.replace(0, body.find('\n'), "");
  // The one guarded YAML reader (size cap, UTF-8, one document, closed quotes).
  auto doc = platform::parse_yaml_document(body, platform::kMaxConfigYamlBytes);
  if (!doc) {
    const platform::YamlError& e = doc.error();
    const std::string where = e.line > 0 ? ":" + std::to_string(e.line) + ":" + std::to_string(e.column) : "";
    return std::unexpected(DetailedError{e.code, source_name + where + ": yaml: " + e.message});
  }
  const YAML::Node root = *doc;
  if (!root.IsMap()) return error_at(source_name, root.Mark(), "document", "not a mapping");

  CameraIntrinsics in;
  const auto w = positive_int(root, "image_width", source_name);
  if (!w) return std::unexpected(w.error());
  const auto h = positive_int(root, "image_height", source_name);
  if (!h) return std::unexpected(h.error());
  in.width_px = *w;
  in.height_px = *h;

  const auto k = matrix_data(root, "camera_matrix", source_name);
  if (!k) return std::unexpected(k.error());
  if (k->size() != 9) {
    return error_at(source_name, root["camera_matrix"].Mark(), "camera_matrix.data",
                    "expected 9 values, got " + std::to_string(k->size()));
  }
  in.fx_px = (*k)[0];
  in.cx_px = (*k)[2];
  in.fy_px = (*k)[4];
  in.cy_px = (*k)[5];
  if ((*k)[3] != 0.0 || (*k)[6] != 0.0 || (*k)[7] != 0.0 || (*k)[8] != 1.0) {
    return error_at(source_name, root["camera_matrix"]["data"].Mark(), "camera_matrix.data",
                    "not a camera matrix [fx s cx, 0 fy cy, 0 0 1]");
  }
  if (auto problem = check_intrinsics(in)) {
    return error_at(source_name,
                    root[problem->in_distortion ? "distortion_coefficients" : "camera_matrix"]["data"].Mark(),
                    problem->field, problem->message);
  }

  if (const YAML::Node model = root["distortion_model"]; model && model.Scalar() != "plumb_bob") {
    return error_at(source_name, model.Mark(), "distortion_model",
                    "unsupported '" + model.Scalar() + "' (only plumb_bob)");
  }
  if (root["distortion_coefficients"]) {
    const auto d = matrix_data(root, "distortion_coefficients", source_name);
    if (!d) return std::unexpected(d.error());
    if (d->size() != 4 && d->size() != 5 && d->size() != 8) {
      return error_at(source_name, root["distortion_coefficients"].Mark(), "distortion_coefficients.data",
                      "expected 4, 5 or 8 values, got " + std::to_string(d->size()));
    }
    for (std::size_t i = 5; i < d->size(); ++i) {
      if ((*d)[i] != 0.0) {
        return error_at(source_name, root["distortion_coefficients"].Mark(), "distortion_coefficients.data",
                        "rational terms k4..k6 are not supported (must be 0)");
      }
    }
    for (std::size_t i = 0; i < 5 && i < d->size(); ++i) in.distortion[i] = (*d)[i];
    if (auto problem = check_intrinsics(in)) {
      return error_at(source_name, root["distortion_coefficients"]["data"].Mark(), problem->field,
                      problem->message);
    }
  }
  if (!CameraModel::create(in)) {
    return error_at(source_name, root.Mark(), "camera_matrix", "not a valid camera");
  }
  return in;
}
}  // namespace

Detailed<CameraIntrinsics> load_camera_info(const std::string& path) {
  auto text = platform::read_text_file_capped(path, platform::kMaxConfigYamlBytes);
  if (!text) return std::unexpected(DetailedError{text.error().code, path + ": " + text.error().message});
  return parse_camera_info(*text, path);
}

}  // namespace footing::geometry::tools
