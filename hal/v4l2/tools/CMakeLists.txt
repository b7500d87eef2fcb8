add_executable(footing-grab footing_grab.cpp)
target_link_libraries(footing-grab PRIVATE footing::hal_v4l2 footing::platform footing::tool footing_warnings)
