cmake_minimum_required(VERSION 3.25)
project(footing VERSION 0.1.0 LANGUAGES C CXX)

# Footing: terrain classification for a small legged robot. See README.md.
# Modules and their allowed dependencies (enforced by footing_check_module_deps below):
#   footing::core          <- nothing but the C++ standard library (no OS headers)
#   footing::locomotion_if <- nothing (freestanding C++17: no heap, no exceptions)
#   footing::perception    <- core, Eigen, Boost headers
#   footing::hal           <- core, perception (pure logic), Linux
#   footing::sim           <- core, perception, hal (the simulator; FOOTING_WITH_SIM)
#   footing::platform      <- core, perception, hal, locomotion_if; sim only through
#                             footing::daemon_sim (the device factory's simulated family)
#   bench, tools, test     <- anything below them; no library links them

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FOOTING_WERROR "Treat warnings as errors" OFF)
option(FOOTING_BUILD_TESTS "Build the unit tests" ON)
option(FOOTING_BUILD_BENCH "Build the benchmarks and the HIL bench's tests" ON)
option(FOOTING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer, no recovery" OFF)
option(FOOTING_BUILD_HOSTED "Build hal/, platform/ and the tools (OFF: only the portable libraries)" ON)
option(FOOTING_WITH_SIM "Build the simulator (sim/) and footingd's sim backends (OFF: a footingd without them)" ON)
if(FOOTING_BUILD_BENCH AND FOOTING_BUILD_HOSTED AND NOT FOOTING_WITH_SIM)
  message(FATAL_ERROR "FOOTING_BUILD_BENCH=ON needs FOOTING_WITH_SIM=ON: the bench runs on the simulator")
endif()

find_program(FOOTING_CCACHE ccache)
if(FOOTING_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FOOTING_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${FOOTING_CCACHE})
endif()

if(FOOTING_SANITIZE)
  # -O1, as the sanitizers' own documentation advises: at Debug's -O0 the instrumented
  # simulator could not ray-cast a scan in its 25 ms, so under a loaded CI machine footingd
  # saw no laser for minutes and its end-to-end tests timed out. Debug's assertions
  # (no NDEBUG) stay on.
  # GCC 12 with the sanitizers at -O1 reports -Wmaybe-uninitialized inside libstdc++'s own
  # std::regex and std::function (a known false positive of instrumented code); the host
  # presets at -O2 keep the warning as an error.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FootingWarnings)
include(FootingDependencies)
include(FootingModules)

enable_testing()

add_subdirectory(locomotion_if)
add_subdirectory(perception)
if(FOOTING_BUILD_HOSTED)
  add_subdirectory(hal)
  add_subdirectory(platform)
endif()
# sim/ and bench/ before tests/, so that tests of their libraries can see whether they
# are built. The simulator (sim/) is in every hosted build with FOOTING_WITH_SIM (the
# default): footingd's simulated devices use it. FOOTING_BUILD_BENCH adds the benchmarks
# and the bench's tests.
if(FOOTING_BUILD_HOSTED AND FOOTING_WITH_SIM)
  add_subdirectory(sim)
  add_subdirectory(bench)
endif()
if(FOOTING_BUILD_TESTS)
  add_subdirectory(tests)
endif()

footing_check_module_deps()
