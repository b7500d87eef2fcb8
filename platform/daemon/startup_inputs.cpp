// See startup_inputs.hpp. Moved out of CompositionRoot::build_pipeline so that
// --check-config runs the same code.
#include "footing/daemon/startup_inputs.hpp"

#include <utility>

#include "footing/intensity/model_codec.hpp"
#include "footing/platform/read_file.hpp"
#include "footing/daemon/sim_devices.hpp"

namespace footing::daemon {

namespace {

// A model file is binary, written by footing-train; its codec validates the content.
// The read is capped: no real model is near 64 MiB.
constexpr std::size_t kMaxModelFileBytes = std::size_t{64} << 20;

Detailed<intensity::IntensityModel> load_model(const std::filesystem::path& file) {
  auto bytes = platform::read_file(file, kMaxModelFileBytes);
  if (!bytes) return std::unexpected(prefixed("perception.model_file", std::move(bytes.error())));
  const std::vector<std::uint8_t> data(bytes->begin(), bytes->end());
  auto m = intensity::decode_model(data);
  if (!m) return std::unexpected(prefixed("perception.model_file: " + file.string(), std::move(m.error())));
  return std::move(*m);
}

}  // namespace

StartupInputs::StartupInputs() = default;
StartupInputs::~StartupInputs() = default;
StartupInputs::StartupInputs(StartupInputs&&) noexcept = default;
StartupInputs& StartupInputs::operator=(StartupInputs&&) noexcept = default;

Detailed<StartupInputs> load_startup_inputs(const platform::DaemonConfig& config, Nanoseconds now_ns) {
  StartupInputs in;
  const bool sim_sensors =
      config.laser.backend == platform::Backend::sim || config.camera.backend == platform::Backend::sim;
  if (sim_sensors) {
    auto w = make_sim_devices(config, now_ns);
    if (!w) return std::unexpected(std::move(w.error()));
    in.sim = std::move(*w);
    in.geometry = in.sim->geometry();
  } else {
    auto g = geometry_from_config(config);
    if (!g) return std::unexpected(std::move(g.error()));
    in.geometry = *g;
  }
  if (!config.perception.model_file.empty()) {
    auto m = load_model(config.perception.model_file);
    if (!m) return std::unexpected(std::move(m.error()));
    in.model = std::make_unique<intensity::IntensityModel>(std::move(*m));
  } else if (!in.sim) {
    return fail(Error::invalid_argument, "perception.model_file is required");
  }
  if (!geometry::CameraModel::create(in.geometry.intrinsics)) {
    return fail(Error::invalid_argument, "camera intrinsics are invalid");
  }
  return in;
}

}  // namespace footing::daemon
