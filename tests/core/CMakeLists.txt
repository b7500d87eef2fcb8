footing_add_test(core SOURCES test_clock.cpp test_point_cloud.cpp test_terrain_class.cpp test_target.cpp
  test_detailed_error.cpp
  LIBS footing::core)
