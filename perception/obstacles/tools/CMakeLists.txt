# Obstacle tools (hosted builds with LIBSVM only): footing-train-obstacles, and the
# feature-file reader and LIBSVM training they share (a library so tests and benchmarks can
# use them too). LIBSVM trains; the robot evaluates the copied model without it
# (footing/obstacles/obstacle_classifier.hpp).
if(NOT TARGET footing_dep::svm)
  return()
endif()
add_library(footing_obstacle_tool_support STATIC feature_table.cpp svm_training.cpp)
target_include_directories(footing_obstacle_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(footing_obstacle_tool_support PUBLIC footing::perception_obstacles footing::core
  PRIVATE footing::platform_io footing_dep::svm footing_warnings)
# Tool code: library code may not link it (only tools, benchmarks and tests).
footing_module(footing_obstacle_tool_support tools ALLOWED core perception platform_io EXTERNAL footing_dep::svm)

add_executable(footing-train-obstacles footing_train_obstacles.cpp)
target_link_libraries(footing-train-obstacles PRIVATE footing_obstacle_tool_support footing::tool footing_warnings)
