// The bench's report directory (format in docs/bench.md, "The report"):
//   metrics.csv           one row per scenario x segmenter x classifier, plus a "streaming" row
//   table.md              accuracy of every segmenter by every classifier, per scenario
//   chart.png             the same as grouped bars (one group per segmenter, one bar per classifier)
//   overlay_<s>.png       Fig. 8: labelled points on the camera image (blue concrete,
//                         green grass, yellow sand, red metal)
//   birdseye_<s>.png      the terrain map around the robot (left) and the truth (right)
//   camera_<s>.png, overlay_<s>.csv        the overlay's camera image and its points
//   birdseye.csv, birdseye_<s>_{map,truth}.pgm  the bird's-eye layers as class values
//   curves_<s>.csv        the scene's intensity model (footing-train --summary's format)
// The pictures written here are quick looks; render_figures() replaces chart.png,
// overlay_<s>.png and birdseye_<s>.png with matplotlib figures (titles, axes with units,
// legends, scale bars) drawn from the data files, and adds chart_classes.png and
// curves_<s>.png.
//   can_<s>.log           the CAN trace in candump's log format
//   gait_<s>.txt          the gait selector's decisions along the path
//   faults.md             each injected fault: counted, detected, recovered, pass/fail
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"

namespace footing::bench::hil {

// Writes everything into dir (created if missing). An error naming the file on I/O errors.
Detailed<void> write_report(const std::string& dir, const std::vector<ScenarioResult>& results,
                            const BenchOptions& options);

// The report's class colours: the terrain palette's (footing/core/terrain_palette.hpp:
// blue concrete, green grass, yellow sand, red metal); `unknown_colour` for unknown, which
// each picture chooses so that it shows (white points over the camera image, grey cells
// in the bird's-eye map).
std::array<std::uint8_t, 3> class_colour(TerrainClass c, std::array<std::uint8_t, 3> unknown_colour) noexcept;

// The matplotlib figures: runs `python script dir` (bench/hil/tools/report_figures.py,
// its output on this process's stdout/stderr). A machine without /usr/bin/python3 or
// python3-matplotlib is no failure of the bench: the outcome says what was skipped.
enum class FiguresOutcome : std::uint8_t { rendered, no_python, no_matplotlib, no_script, failed };
struct FiguresResult {
  FiguresOutcome outcome = FiguresOutcome::failed;
  std::string message;  // what was skipped or went wrong; empty when rendered (the script says what it wrote)
};
// Runs `python args...` (posix_spawn, no shell: each argument stays one) and waits;
// status: waitpid's. Returns what went wrong starting or waiting for it, empty if nothing.
std::string run_python(const std::string& python, std::vector<std::string> args, int& status);
// "exit status N" or "killed by signal N", of a waitpid status.
std::string exit_description(int status);

// Where the build found the script (the source tree's bench/hil/tools/report_figures.py).
const char* default_figures_script() noexcept;
// bench/objects/object_metrics.py: object_metrics.csv from --object-features' table.
const char* default_object_metrics_script() noexcept;
FiguresResult render_figures(const std::string& dir, const std::string& python = "/usr/bin/python3",
                             const std::string& script = default_figures_script());

// p in 0..100 of a sample (nearest rank); 0 for an empty sample.
double percentile(std::vector<double> values, double p);

}  // namespace footing::bench::hil
