# Diagnostics of the terrain map's elevation error (issue 14): footing-tilt-bias places the
# simulated laser's points with the pipeline's geometry and splits their height error
# against the ray-cast truth by tilt direction (up / down sweep) and range.
add_executable(footing-tilt-bias footing_tilt_bias.cpp)
target_link_libraries(footing-tilt-bias PRIVATE footing::sim_devices footing::tool footing_warnings)
