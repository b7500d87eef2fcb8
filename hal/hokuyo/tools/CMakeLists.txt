add_executable(footing-scan footing_scan.cpp)
target_link_libraries(footing-scan PRIVATE footing::hal_hokuyo footing::platform footing::tool footing_warnings)
