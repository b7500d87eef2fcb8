footing_add_test(mapping SOURCES test_terrain_grid.cpp test_terrain_map.cpp test_potts_crf.cpp
  test_pose_covariance.cpp
  LIBS footing::perception_mapping footing::perception_geometry footing_test_alloc_counter)
