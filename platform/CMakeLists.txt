# platform/: clocks, threads, queues, configuration, logging, file formats, the
# composition root and the on-board daemon. Everything that touches Linux and is not
# a device lives here.
file(GLOB platform_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
footing_library(platform MODULE platform
  ALLOWED core perception hal locomotion_if
  EXTERNAL footing_dep::png footing_dep::yaml_cpp footing_dep::boost
  SOURCES ${platform_sources}
  PUBLIC_LIBS footing::core footing::hal_interfaces footing_dep::boost
  PRIVATE_LIBS footing_dep::png footing_dep::yaml_cpp)

foreach(part tool pipeline daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
