# The simulated world of the HIL bench (bench/world). Built only where the bench is.
# tests/ is configured before bench/, so the library target does not exist yet here:
# the guard asks whether bench/ will be added, and the link resolves at generate time.
if(TARGET footing_bench_world OR (FOOTING_BUILD_BENCH AND FOOTING_BUILD_HOSTED))
  footing_add_test(world
    SOURCES test_scene.cpp test_raycast.cpp test_laser.cpp test_camera.cpp test_collect.cpp
    LIBS footing::bench_world footing::platform
    LABELS bench)
endif()
