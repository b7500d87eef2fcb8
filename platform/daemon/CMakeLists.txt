# footingd: the composition root (library footing::daemon, so tests can drive its loop)
# and the program. Packaging (install rules, CPack) is in platform/packaging/.
footing_library(daemon MODULE platform
  ALLOWED core perception hal locomotion_if platform
  SOURCES command_line.cpp composition_root.cpp
  PUBLIC_LIBS footing::platform footing::hal footing::locomotion_if)
target_compile_definitions(footing_daemon PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

add_executable(footingd main.cpp)
target_link_libraries(footingd PRIVATE footing::daemon footing::platform footing_warnings)
target_compile_definitions(footingd PRIVATE FOOTING_VERSION="${PROJECT_VERSION}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../packaging/CMakeLists.txt OPTIONAL)
