# Fixture: a library nobody declared (plain add_library, no module). Configuration must
# fail: an undeclared library would escape every link rule.
cmake_minimum_required(VERSION 3.25)
project(undeclared_library LANGUAGES NONE)
include(${FOOTING_CMAKE_DIR}/FootingModules.cmake)
add_library(footing_core_x INTERFACE)
footing_module(footing_core_x core)
add_library(footing_stray INTERFACE)
target_link_libraries(footing_stray INTERFACE footing_core_x)
footing_check_module_deps()
