footing_add_test(core SOURCES test_clock.cpp test_point_cloud.cpp test_terrain_class.cpp test_target.cpp
  test_detailed_error.cpp
  LIBS footing::core)

# test_target checks that the binary is built for the architecture CMake was configured for.
string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" footing_processor)
if(footing_processor MATCHES "^(aarch64|arm64)$")
  set(footing_configured_arch aarch64)
elseif(footing_processor MATCHES "^arm")
  set(footing_configured_arch arm)
elseif(footing_processor MATCHES "^(x86_64|amd64)$")
  set(footing_configured_arch x86_64)
else()
  set(footing_configured_arch other)
endif()
target_compile_definitions(test_core PRIVATE FOOTING_CONFIGURED_ARCH="${footing_configured_arch}")

# The one terrain palette (footing/core/terrain_palette.hpp) and the pictures drawn from it.
footing_add_test(core_terrain_palette SOURCES test_terrain_palette.cpp test_terrain_legend.cpp LIBS footing::core)
