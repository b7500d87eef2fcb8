add_executable(footing-candump footing_candump.cpp)
target_link_libraries(footing-candump PRIVATE footing::hal_socketcan footing::platform footing::tool footing_warnings)
