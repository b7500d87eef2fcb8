// A route run kept on disk (docs/file-formats.md, "Route run files"), so the localisation
// tests can be run again on the same runs without simulating them again
// (footing-localise --from-runs): the route map as a saved map file (FTLM) and the
// observations as a CSV table, one row per observed cell.
#pragma once

#include <string>
#include <vector>

#include "footing/bench/hil/localisation_capture.hpp"
#include "footing/core/detailed_error.hpp"

namespace footing::bench::localisation_protocol {

// The observations table's columns, in order; its header is them joined by commas.
inline constexpr const char* kObservationFields[] = {
    "observation", "t_s",      "robot_x_m", "robot_y_m", "robot_z_m",  "robot_yaw_rad", "cell_x_m",
    "cell_y_m",    "height_m", "p_grass",   "p_sand",    "p_concrete", "p_metal"};
inline constexpr std::uintmax_t kMaxObservationsBytes = std::uintmax_t{256} << 20U;

// stem + ".ftlm" and stem + "_observations.csv". io_error naming the file.
[[nodiscard]] Detailed<void> write_run(const std::string& stem, const hil::LocalisationCapture& capture);

// Reads both back into capture.route_map and capture.observations (the robot's pose from
// x, y, z and yaw). Errors name the file, and the line and field where there is one.
[[nodiscard]] Detailed<void> read_run(const std::string& stem, hil::LocalisationCapture& capture);

}  // namespace footing::bench::localisation_protocol
