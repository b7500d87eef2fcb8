// The camera_info reader on the schema layer (yaml_schema.hpp): every error at once, each
// with the file, line:column and key path. A foreign format: keys this reader does not
// use (camera_name, rows, cols, rectification and projection matrices) are accepted.
#include "footing/platform/camera_info_yaml.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "footing/platform/read_file.hpp"
#include "footing/platform/yaml_document.hpp"
#include "footing/platform/yaml_schema.hpp"

namespace footing::geometry::tools {

namespace {

using platform::schema::Section;

constexpr int kMaxImageSidePx = 8192;

void read_camera_info(Section& top, CameraIntrinsics& in, std::optional<ImageSize> expected) {
  top.allow_others();
  top.integer("image_width", in.width_px, 1, kMaxImageSidePx, platform::schema::required);
  top.integer("image_height", in.height_px, 1, kMaxImageSidePx, platform::schema::required);
  const bool size_ok = in.width_px > 0 && in.height_px > 0;
  if (expected && size_ok && (in.width_px != expected->width_px || in.height_px != expected->height_px)) {
    top.error_at("image_width", "calibration is for " + std::to_string(in.width_px) + "x" +
                                    std::to_string(in.height_px) + " but camera is configured " +
                                    std::to_string(expected->width_px) + "x" +
                                    std::to_string(expected->height_px));
  }

  // The ranges a real calibration falls in (docs/reliability.md, "camera_info"): focal
  // lengths 0.05..50 times the image's larger side (a fisheye to a long telephoto), the
  // principal point on the image, |k1|, |k2|, |k3| <= 10 and |p1|, |p2| <= 1.
  if (Section k = top.section("camera_matrix", platform::schema::required); k.present()) {
    k.allow_others();
    std::array<double, 9> m{};
    const std::size_t before = k.error_count();
    k.reals("data", m, platform::schema::kAnyNumber, platform::schema::required);
    if (k.error_count() == before) {
      in.fx_px = m[0];
      in.cx_px = m[2];
      in.fy_px = m[4];
      in.cy_px = m[5];
      if (m[3] != 0.0 || m[6] != 0.0 || m[7] != 0.0 || m[8] != 1.0) {
        k.error_at("data", "not a camera matrix [fx s cx, 0 fy cy, 0 0 1]");
      } else if (size_ok) {
        const double side = std::max(in.width_px, in.height_px);
        k.check_item("data", 0, in.fx_px, {0.05 * side, 50.0 * side}, "fx");
        k.check_item("data", 4, in.fy_px, {0.05 * side, 50.0 * side}, "fy");
        k.check_item("data", 2, in.cx_px, {0.0, static_cast<double>(in.width_px)}, "cx");
        k.check_item("data", 5, in.cy_px, {0.0, static_cast<double>(in.height_px)}, "cy");
      }
    }
  }

  bool plumb_bob = true;
  top.choice("distortion_model", plumb_bob, {{"plumb_bob", true}});

  if (Section d = top.section("distortion_coefficients"); d.present()) {
    d.allow_others();
    std::vector<double> v;
    const std::size_t before = d.error_count();
    d.real_list("data", 4, 8, platform::schema::required, &v);
    if (d.error_count() != before) return;
    if (v.size() != 4 && v.size() != 5 && v.size() != 8) {
      return d.error_at("data", "expected 4, 5 or 8 values, got " + std::to_string(v.size()));
    }
    for (std::size_t i = 5; i < v.size(); ++i) {
      if (v[i] != 0.0) d.error_at_item("data", i, "rational terms k4..k6 are not supported (must be 0)");
    }
    constexpr std::array<const char*, 5> kNames = {"k1", "k2", "p1", "p2", "k3"};
    constexpr std::array<double, 5> kLimits = {10.0, 10.0, 1.0, 1.0, 10.0};
    for (std::size_t i = 0; i < 5 && i < v.size(); ++i) {
      d.check_item("data", i, v[i], {-kLimits[i], kLimits[i]}, kNames[i]);
      in.distortion[i] = v[i];
    }
  }
}

}  // namespace

std::expected<CameraIntrinsics, LoadError> parse_camera_info(std::string_view text,
                                                             const std::string& source_name,
                                                             std::optional<ImageSize> expected) {
  platform::schema::Context ctx;
  ctx.file = source_name;
  const auto fail = [&ctx]() {
    return std::unexpected(platform::file_errors(Error::parse_error, std::move(ctx).sorted_errors()));
  };
  std::string body(text);
  // cv::FileStorage writes a "%YAML:1.0" directive that yaml-cpp rejects; blank it out
  // (keeping the line so that line numbers stay right).
  if (body.rfind("%YAML:", 0) == 0) body.replace(0, body.find('\n'), "");
  // The one guarded YAML reader (size cap, UTF-8, one document, closed quotes).
  auto doc = platform::parse_yaml_document(body, platform::kMaxConfigYamlBytes);
  if (!doc) {
    ctx.yaml_error(doc.error());
    return fail();
  }
  CameraIntrinsics in;  // width and height 0 until read
  // The schema indexes only maps, so yaml-cpp should not throw; a walk that does not fit
  // the document (`camera_matrix: 5`, found by fuzz_camera_info) is bad input all the same.
  try {
    Section top(ctx, *doc, "", source_name);
    if (top.is_map()) read_camera_info(top, in, expected);
  } catch (const YAML::Exception& e) {
    ctx.error(source_name, e.mark, "", e.msg);
  }
  if (ctx.errors.empty() && !CameraModel::create(in)) {
    ctx.error(source_name, doc->Mark(), "camera_matrix", "not a valid camera");
  }
  if (!ctx.errors.empty()) return fail();
  return in;
}

std::expected<CameraIntrinsics, LoadError> load_camera_info(const std::string& path,
                                                            std::optional<ImageSize> expected) {
  auto text = platform::read_file(path, platform::kMaxConfigYamlBytes);
  if (!text) return std::unexpected(platform::file_errors(path, std::move(text.error())));
  return parse_camera_info(*text, path, expected);
}

}  // namespace footing::geometry::tools
