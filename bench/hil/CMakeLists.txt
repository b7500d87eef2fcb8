# The hardware-in-the-loop bench: the on-board pipeline run through the simulated HAL
# (the real Hokuyo driver on the simulated sensor's SCIP bytes, the simulated camera's
# YUYV/MJPEG frames, the simulated CAN bus) against the simulated world's ground truth
# (sim/), and the scoring and report. The rig's devices come from footingd's device
# factory (footing::device_factory) wherever footingd has the same device.
#   bench_run         run_scenario(): the loop on simulated time, one driver read a step
#   rig               the world, the simulated HAL, the drivers and the on-board pipeline
#   sweep_evaluation  the paper's batch Algorithm 1 per sweep, every segmenter x classifier
#   fault_schedule    faults injected when due and judged on the heartbeat
#   gait_side         the gait controller's node: CAN trace, receiver, gait decisions
#   map_scoring       the terrain map against the ground truth (issue 14 scores)
#   birdseye          the terrain map beside the ground truth at the end of a run
#   bench_options     option names and --faults parsing
#   report            table.md, metrics.csv, faults.md, the figures' data and quick-look images
#   obstacle_evaluation  the ground estimator per sweep against the per-return truth (issue 15)
#   object_evaluation the obstacle points' clusters, features and truth per sweep (issue 19)
#   obstacle_report   obstacle_metrics.csv, the obstacle features file's preamble
#   map_report        map_metrics.csv, the map section of table.md, the map layers for the figures
#   tilt_check        placed step times and tilt angles against the truth, by sweep direction
#   figures           runs tools/report_figures.py (matplotlib) over a report directory
footing_library(bench_hil MODULE bench ALLOWED core perception hal locomotion_if platform sim tools
  SOURCES
    src/bench_run.cpp
    src/bench_options.cpp
    src/birdseye.cpp
    src/fault_schedule.cpp
    src/gait_side.cpp
    src/map_scoring.cpp
    src/map_report.cpp
    src/obstacle_evaluation.cpp
    src/object_evaluation.cpp
    src/obstacle_report.cpp
    src/rig.cpp
    src/sweep_evaluation.cpp
    src/tilt_check.cpp
    src/report.cpp
    src/figures.cpp
  PUBLIC_LIBS footing::device_factory footing::sim_devices footing::sim_world footing::hal_hokuyo footing::hal_sim footing::hal_sim_camera
              footing::hal_sim_can footing::onboard_core footing::platform footing::core
              footing::perception_obstacles footing::perception_objects
              footing::perception_localisation
  PRIVATE_LIBS footing_intensity_tool_support)
# The figures' script and the object classifier's scoring, run from the source tree
# (docs/bench.md, "The report"; docs/objects.md).
target_compile_definitions(footing_bench_hil PRIVATE
  FOOTING_REPORT_FIGURES_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/tools/report_figures.py"
  FOOTING_OBJECT_METRICS_SCRIPT="${PROJECT_SOURCE_DIR}/bench/objects/object_metrics.py")

add_executable(footing-bench tools/footing_bench.cpp)
target_link_libraries(footing-bench PRIVATE footing::bench_hil footing::tool footing_warnings)
