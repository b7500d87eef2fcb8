# Tools of perception_segmentation (hosted builds only).
add_executable(footing-segment footing_segment.cpp)
target_link_libraries(footing-segment PRIVATE footing::perception_segmentation footing::platform footing::tool
  footing_warnings)
