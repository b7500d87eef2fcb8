# The hardware-in-the-loop bench: the on-board pipeline run through the simulated HAL
# (the real Hokuyo driver on the simulated sensor's SCIP bytes, the simulated camera's
# YUYV/MJPEG frames, the simulated CAN bus) against the simulated world's ground truth.
add_library(footing_bench_hil STATIC
  src/sim_link_transport.cpp
  src/world_range_source.cpp
  src/bench_run.cpp
  src/report.cpp
  src/scene_setup.cpp)
add_library(footing::bench_hil ALIAS footing_bench_hil)
target_include_directories(footing_bench_hil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(footing_bench_hil
  PUBLIC footing::bench_world footing::hal_hokuyo footing::hal_sim footing::hal_sim_camera footing::hal_sim_can
         footing::terrain_pipeline footing::platform footing::core
  PRIVATE footing_warnings)

add_executable(footing-bench tools/footing_bench.cpp)
target_link_libraries(footing-bench PRIVATE footing::bench_hil footing::tool footing_warnings)
