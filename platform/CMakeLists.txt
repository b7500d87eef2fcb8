# platform/: clocks, threads, queues, configuration, logging, file formats, the
# composition root and the on-board daemon. Everything that touches Linux and is not
# a device lives here.
add_subdirectory(io)

file(GLOB platform_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
footing_library(platform MODULE platform
  ALLOWED core perception hal locomotion_if platform_io
  EXTERNAL footing_dep::png footing_dep::yaml_cpp footing_dep::boost footing_dep::eigen
  SOURCES ${platform_sources}
  PUBLIC_LIBS footing::core footing::platform_io footing::hal_interfaces footing::perception_geometry footing_dep::boost
  PRIVATE_LIBS footing_dep::png footing_dep::yaml_cpp)

foreach(part tool foxglove onboard_core live_view daemon export)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
