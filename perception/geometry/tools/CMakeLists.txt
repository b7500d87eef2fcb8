# Tools of perception_geometry (hosted builds only): the camera_info YAML loader (a small
# library, since perception itself must not parse files) and footing-camera-info.
add_library(footing_geometry_camera_info STATIC camera_info_yaml.cpp)
target_include_directories(footing_geometry_camera_info PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(footing_geometry_camera_info
  PUBLIC footing::perception_geometry PRIVATE footing::platform footing_dep::yaml_cpp footing_warnings)
add_library(footing::geometry_camera_info ALIAS footing_geometry_camera_info)

add_executable(footing-camera-info footing_camera_info.cpp)
target_link_libraries(footing-camera-info PRIVATE footing::geometry_camera_info footing::tool footing_warnings)
