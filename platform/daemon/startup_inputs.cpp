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

Result<intensity::IntensityModel> load_model(const std::filesystem::path& file, std::string* error) {
  auto bytes = platform::read_file(file, kMaxModelFileBytes);
  if (!bytes) {
    if (error != nullptr) *error = "perception.model_file: " + bytes.error().message();
    return fail(bytes.error().code);
  }
  const std::vector<std::uint8_t> data(bytes->begin(), bytes->end());
  auto m = intensity::decode_model(data);
  if (!m) {
    if (error != nullptr) *error = "perception.model_file: " + file.string() + ": " + m.error().message;
    return fail(m.error().code);
  }
  return std::move(*m);
}

}  // namespace

StartupInputs::StartupInputs() = default;
StartupInputs::~StartupInputs() = default;
StartupInputs::StartupInputs(StartupInputs&&) noexcept = default;
StartupInputs& StartupInputs::operator=(StartupInputs&&) noexcept = default;

Result<StartupInputs> load_startup_inputs(const platform::DaemonConfig& config, Nanoseconds now_ns,
                                          std::string* error) {
  StartupInputs in;
  const bool sim_sensors =
      config.laser.backend == platform::Backend::sim || config.camera.backend == platform::Backend::sim;
  if (sim_sensors) {
    auto w = make_sim_devices(config, now_ns, error);
    if (!w) return fail(w.error());
    in.sim = std::move(*w);
    in.geometry = in.sim->geometry();
  } else {
    auto g = geometry_from_config(config, error);
    if (!g) return fail(g.error());
    in.geometry = *g;
  }
  if (!config.perception.model_file.empty()) {
    auto m = load_model(config.perception.model_file, error);
    if (!m) return fail(m.error());
    in.model = std::make_unique<intensity::IntensityModel>(std::move(*m));
  } else if (!in.sim) {
    if (error != nullptr) *error = "perception.model_file is required";
    return fail(Error::invalid_argument);
  }
  if (!geometry::CameraModel::create(in.geometry.intrinsics)) {
    if (error != nullptr) *error = "camera intrinsics are invalid";
    return fail(Error::invalid_argument);
  }
  return in;
}

}  // namespace footing::daemon
