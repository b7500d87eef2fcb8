#include "camera_info_yaml.hpp"

#include <vector>

#include <yaml-cpp/yaml.h>

#include "footing/platform/read_file.hpp"

namespace footing::geometry::tools {

namespace {

std::unexpected<LoadError> error_at(const std::string& source, const YAML::Mark& mark,
                                    const std::string& field, const std::string& what) {
  // yaml-cpp counts lines from 0; a missing node has no mark (line -1).
  const std::string where = mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "";
  return std::unexpected(LoadError{source + where + ": " + field + ": " + what});
}

std::expected<std::vector<double>, LoadError> matrix_data(const YAML::Node& root, const std::string& key,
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

std::expected<int, LoadError> positive_int(const YAML::Node& root, const std::string& key,
                                           const std::string& source) {
  const YAML::Node n = root[key];
  if (!n) return error_at(source, root.Mark(), key, "missing");
  try {
    const int v = n.as<int>();
    if (v <= 0) return error_at(source, n.Mark(), key, "must be positive, got " + n.Scalar());
    return v;
  } catch (const YAML::Exception&) {
    return error_at(source, n.Mark(), key, "not an integer: " + n.Scalar());
  }
}

}  // namespace

std::expected<CameraIntrinsics, LoadError> parse_camera_info(std::string_view text,
                                                             const std::string& source_name) {
  std::string body(text);
  // cv::FileStorage writes a "%YAML:1.0" directive that yaml-cpp rejects; blank it out
  // (keeping the line so that line numbers stay right).
  if (body.rfind("%YAML:", 0) == 0) body.replace(0, body.find('\n'), "");
  YAML::Node root;
  try {
    root = YAML::Load(body);
  } catch (const YAML::ParserException& e) {
    return error_at(source_name, e.mark, "yaml", e.msg);
  }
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
  if (!(in.fx_px > 0.0 && in.fy_px > 0.0)) {
    return error_at(source_name, root["camera_matrix"].Mark(), "camera_matrix.data",
                    "focal lengths must be positive");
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
  }
  if (!CameraModel::create(in)) {
    return error_at(source_name, root.Mark(), "camera_matrix", "not a valid camera");
  }
  return in;
}

std::expected<CameraIntrinsics, LoadError> load_camera_info(const std::string& path) {
  const auto text = platform::read_file(path);
  if (!text) return std::unexpected(LoadError{text.error().message()});
  return parse_camera_info(*text, path);
}

}  // namespace footing::geometry::tools
