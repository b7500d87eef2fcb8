# Tools of perception_geometry (hosted builds only): footing-camera-info. The camera_info
# YAML reader it uses is platform code (footing/platform/camera_info_yaml.hpp), since
# perception itself must not parse files.
add_executable(footing-camera-info footing_camera_info.cpp)
target_link_libraries(footing-camera-info PRIVATE footing::platform footing::tool footing_warnings)
