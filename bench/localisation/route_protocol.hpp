// Issue 19's route protocol, the localisation side (docs/localisation.md, "The route
// protocol"): one run's observations localised on a map built by another run of the same
// route, with the drifting odometry a legged robot has, judged against the true poses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "footing/bench/hil/localisation_capture.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/image.hpp"
#include "footing/localisation/particle_filter.hpp"

namespace footing::bench::localisation_protocol {

namespace loc = footing::localisation;

// The odometry the filter is given: the true motion between two observations with a
// systematic error and noise, as legged odometry drifts (docs/localisation.md: leg
// kinematics misjudge the stride by a few percent on slipping ground; an uncalibrated MEMS
// gyro's bias turns the heading by a fraction of a degree a second).
struct OdometryDrift {
  double scale_error = 0.03;           // |stride error|, its sign drawn per test
  double yaw_rate_bias_radps = 0.005;  // its sign drawn per test (0.29 deg/s)
  double trans_noise_per_m = 0.02;     // sigma of each component per metre moved
  double yaw_noise_per_m = 0.01;       // rad per metre moved
};

struct TestConfig {
  float start_sigma_xy_m = 0.3F;  // particles drawn around the true start pose
  float start_sigma_yaw_rad = 0.1F;
  float success_radius_m = 0.5F;  // success: the estimate within it at every update
  OdometryDrift drift;
  std::uint32_t seed = 1;  // the odometry's errors
};

// One update of a test.
struct TrackPoint {
  double t_s = 0.0;
  loc::Pose2 truth, estimate, odometry;  // odometry: dead reckoning from the true start
  float spread_m = 0.0F;                 // sqrt(std_x^2 + std_y^2)
  float ess_fraction = 0.0F;
  float error_m = 0.0F, odometry_error_m = 0.0F;
  std::uint32_t cells = 0;
};

struct TestResult {
  bool succeeded = false;
  std::size_t updates = 0;
  double max_error_m = 0.0, final_error_m = 0.0, odometry_max_error_m = 0.0;
  double first_failure_s = -1.0;  // simulated time of the first update outside the radius
  double median_update_ms = 0.0;  // thread CPU time of predict + update + report
  double mean_cells = 0.0;
  std::vector<TrackPoint> track;
  // The particles (x, y) at the first, middle and last update, for the picture.
  std::vector<std::vector<std::array<float, 2>>> snapshots;
  loc::ParticleFilterCounts counts;  // this test's (the filter's counts differenced)
};

// The observations with only the cells inside `part`'s rectangle whose grid index (in
// `kept`, the grid they were captured on) is a multiple of part.spacing / kept.spacing.
// Observations left without a cell are dropped.
[[nodiscard]] std::vector<hil::CapturedObservation> select_cells(
    std::span<const hil::CapturedObservation> run, const loc::ObservationGrid& kept,
    const loc::ObservationGrid& part);

// Runs one test on `filter` (built on the other run's map; reset here). invalid_argument
// when the run has fewer than two observations.
[[nodiscard]] Detailed<TestResult> run_test(loc::ParticleFilter& filter,
                                            std::span<const hil::CapturedObservation> run,
                                            const TestConfig& config);

// The map (most likely class per labelled cell; obstacles as the filter sees them black,
// cells never observed dark), the true track white, the estimate red, dead reckoning
// orange, the particles magenta at three moments. One pixel per `cells_per_pixel` cells;
// the route's x to the right.
[[nodiscard]] ImageRgb8 draw_test(const loc::SavedMap& map, const loc::ParticleFilter& filter,
                                  const TestResult& result, int cells_per_pixel);

}  // namespace footing::bench::localisation_protocol
