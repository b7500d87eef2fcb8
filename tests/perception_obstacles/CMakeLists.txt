footing_add_test(obstacles SOURCES test_ground_plane.cpp test_point_features.cpp test_obstacle_model.cpp
  LIBS footing::perception_obstacles footing_test_alloc_counter)
# Training with LIBSVM (perception/obstacles/tools) and the in-memory decision against
# LIBSVM's svm_predict_values; where the tools are built (hosted, with libsvm-dev).
if(TARGET footing_obstacle_tool_support)
  footing_add_test(obstacle_training SOURCES test_obstacle_training.cpp
    LIBS footing_obstacle_tool_support footing_dep::svm)
endif()
# The trainer and footing-bench --obstacle-model run for real (a small feature file, a
# malformed one, a model with one corrupted byte).
if(TARGET footing-train-obstacles AND NOT CMAKE_CROSSCOMPILING)
  set(_bench "")
  if(TARGET footing-bench)
    set(_bench $<TARGET_FILE:footing-bench>)
  endif()
  add_test(NAME obstacle_model_cli
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/obstacle_model_cli_test.py
            $<TARGET_FILE:footing-train-obstacles> ${_bench})
  set_tests_properties(obstacle_model_cli PROPERTIES LABELS "unit;tools")
endif()
