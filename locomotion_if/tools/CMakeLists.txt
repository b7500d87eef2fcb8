# Host tools for the terrain contract (hosted builds only; they may use files, the
# platform helpers and the HAL, the module rules for the freestanding library do not
# apply here).
add_executable(footing-gaitsel footing_gaitsel.cpp)
target_link_libraries(footing-gaitsel PRIVATE footing::locomotion_if footing::platform footing::hal footing::tool
  footing_warnings)
# hal/ is configured after this folder: test for the backend the way hal/ does.
if(EXISTS ${CMAKE_SOURCE_DIR}/hal/socketcan/CMakeLists.txt)
  target_link_libraries(footing-gaitsel PRIVATE footing::hal_socketcan)
  target_compile_definitions(footing-gaitsel PRIVATE FOOTING_GAITSEL_HAVE_SOCKETCAN=1)
else()
  target_compile_definitions(footing-gaitsel PRIVATE FOOTING_GAITSEL_HAVE_SOCKETCAN=0)
endif()
