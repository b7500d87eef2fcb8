footing_add_test(obstacles SOURCES test_ground_plane.cpp test_point_features.cpp
  LIBS footing::perception_obstacles footing_test_alloc_counter)
