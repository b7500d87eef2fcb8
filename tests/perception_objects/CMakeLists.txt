footing_add_test(objects
  SOURCES
    test_euclidean_clusters.cpp
    test_object_features.cpp
  LIBS footing::perception_objects footing_test_alloc_counter)
# The synthetic sweep of the obstacle tests (synthetic_sweep.hpp).
target_include_directories(test_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../perception_obstacles)
