footing_add_test(obstacles SOURCES test_ground_plane.cpp test_point_features.cpp test_obstacle_model.cpp
  LIBS footing::perception_obstacles footing_test_alloc_counter)
# Training with LIBSVM (perception/obstacles/tools) and the in-memory decision against
# LIBSVM's svm_predict_values; where the tools are built (hosted, with libsvm-dev).
if(TARGET footing_obstacle_tool_support)
  footing_add_test(obstacle_training SOURCES test_obstacle_training.cpp
    LIBS footing_obstacle_tool_support footing_dep::svm)
endif()
