# The hardware-in-the-loop bench: the on-board pipeline run through the simulated HAL
# (the real Hokuyo driver on the simulated sensor's SCIP bytes, the simulated camera's
# YUYV/MJPEG frames, the simulated CAN bus) against the simulated world's ground truth
# (sim/), and the scoring and report.
footing_library(bench_hil MODULE bench ALLOWED core perception hal locomotion_if platform sim
  SOURCES
    src/bench_run.cpp
    src/report.cpp
  PUBLIC_LIBS footing::sim_devices footing::sim_world footing::hal_hokuyo footing::hal_sim footing::hal_sim_camera
              footing::hal_sim_can footing::onboard_core footing::platform footing::core)

add_executable(footing-bench tools/footing_bench.cpp)
target_link_libraries(footing-bench PRIVATE footing::bench_hil footing::tool footing_warnings)
