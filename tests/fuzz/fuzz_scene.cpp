// libFuzzer target: the bench scene schema (scene.cpp) from YAML text. parse_scene must
// return a value whatever the text (no exception escapes: libFuzzer reports one as a
// crash): a scene that validates, with finite geometry and the documented counts, or an
// error list whose entries each name the file and say something.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>

#include "footing/sim/world/scene.hpp"

using namespace footing::sim::world;

// scene.cpp's load_scenario() looks names up in the table generated from bench/scenarios
// at build time; the fuzzer never calls it, so an empty table stands in.
std::span<const BuiltinScenario> footing::sim::world::builtin_scenarios() noexcept {
  return {};
}

namespace {

void finite(double v) {
  if (!std::isfinite(v)) std::abort();
}

void check_polygon(const std::vector<Vec2>& poly) {
  if (poly.size() < 3) std::abort();
  for (const Vec2& p : poly) {
    finite(p.x);
    finite(p.y);
  }
}

void check_ok(const Scene& s) {
  if (!validate_scene(s)) std::abort();  // parse_scene promises a validated scene
  for (const Patch& p : s.patches) check_polygon(p.polygon);
  for (const Shade& sh : s.lighting.shade) check_polygon(sh.polygon);
  for (const Obstacle& o : s.obstacles) {
    finite(o.center_m.x);
    finite(o.center_m.y);
  }
  const CameraMount& c = s.sensor.camera;
  if (c.width_px <= 0 || c.height_px <= 0 || !(c.fx > 0.0) || !(c.fy > 0.0)) std::abort();
  finite(c.fx);
  finite(c.fy);
  finite(s.tilt.period_s);
  if (!(s.tilt.period_s > 0.0)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto scene = parse_scene(text, "fuzz.yaml");
  if (scene) {
    check_ok(*scene);
    return 0;
  }
  // Every error has a file (the source name), a message and, past the YAML reader, a
  // position; the message lists them all.
  const SceneError& e = scene.error();
  if (e.message.empty() || e.errors.empty()) std::abort();
  for (const auto& one : e.errors) {
    if (one.file != "fuzz.yaml" || one.message.empty() || one.line < 0 || one.column < 0) std::abort();
    if (e.message.find(one.message) == std::string::npos) std::abort();
  }
  return 0;
}
