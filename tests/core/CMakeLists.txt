footing_add_test(core SOURCES test_clock.cpp test_point_cloud.cpp test_terrain_class.cpp test_target.cpp
  LIBS footing::core)
# The one terrain palette (footing/core/terrain_palette.hpp) and the pictures drawn from it.
footing_add_test(core_terrain_palette SOURCES test_terrain_palette.cpp LIBS footing::core)
