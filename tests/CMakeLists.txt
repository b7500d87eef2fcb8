# Unit tests: Catch2 2.13 (Debian's catch2). One executable per area; each is one ctest
# test, run under qemu-user in cross builds (CMAKE_CROSSCOMPILING_EMULATOR).
#
# footing_add_test(<name> SOURCES ... LIBS ... [LABELS ...]) adds executable test_<name>.
add_library(footing_catch_main STATIC support/catch_main.cpp)
target_link_libraries(footing_catch_main PUBLIC footing_dep::catch2)
target_compile_definitions(footing_catch_main PUBLIC CATCH_CONFIG_FAST_COMPILE)
# Header-only helpers shared by several areas' tests (support/*.hpp).
target_include_directories(footing_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
# Test support libraries form the module `test`: they may link anything, nothing links them
# but tests (docs/architecture.md).
set(FOOTING_TEST_ALLOWED core locomotion_if perception hal sim platform tools bench)
footing_module(footing_catch_main test ALLOWED ${FOOTING_TEST_ALLOWED} EXTERNAL footing_dep::catch2)

# The one allocation counter (support/alloc_counter.hpp): replaces the global operator
# new/delete, every form, and counts per thread. Any test of the real-time contract
# ("allocates nothing after start-up") links it.
add_library(footing_test_alloc_counter STATIC support/alloc_counter.cpp)
target_include_directories(footing_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(footing_test_alloc_counter PRIVATE footing_warnings)
footing_module(footing_test_alloc_counter test ALLOWED ${FOOTING_TEST_ALLOWED})


# The project's own test data (real captures, with provenance): in the repository, so a bare
# clone runs every test.
set(FOOTING_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One precompiled Catch2 header that every test executable reuses (REUSE_FROM). A PCH of
# catch.hpp with -g is ~95 MB; one per test executable came to ~4 GB per preset and filled
# CI's disk. The reusing targets must compile with the same flags, and they do: the
# warnings, the sanitizers and -fPIE are global. GCC refuses the header where a macro
# defined when it was made is undefined when it is used, so the PCH target defines only
# footing_catch_main's CATCH_CONFIG_FAST_COMPILE; the tests' own definitions (their
# folders, FOOTING_UNDER_EMULATION, ...) are ones catch.hpp never reads, which GCC allows.
# It is an executable (a Catch2 runner with no tests, never a ctest) so that it compiles
# with -fPIE like the tests; an object library would compile with -fPIC, and GCC refuses a
# header precompiled with the other setting.
add_executable(footing_test_pch support/pch_anchor.cpp)
target_link_libraries(footing_test_pch PRIVATE footing_catch_main footing_warnings)
target_precompile_headers(footing_test_pch PRIVATE <catch2/catch.hpp>)

function(footing_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE footing_catch_main footing_warnings ${ARG_LIBS})
  target_compile_definitions(test_${name} PRIVATE
    FOOTING_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FOOTING_TEST_DATA_DIR="${FOOTING_TEST_DATA_DIR}")
  target_precompile_headers(test_${name} REUSE_FROM footing_test_pch)
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES LABELS "unit;${ARG_LABELS}")
endfunction()

# footing_test_under_emulation(<name>...): defines FOOTING_UNDER_EMULATION (1 in cross builds,
# run under qemu-user; 0 natively) for tests whose real-time checks skip themselves there.
function(footing_test_under_emulation)
  if(CMAKE_CROSSCOMPILING)
    set(v 1)
  else()
    set(v 0)
  endif()
  foreach(t IN LISTS ARGN)
    target_compile_definitions(test_${t} PRIVATE FOOTING_UNDER_EMULATION=${v})
  endforeach()
endfunction()

# Every subfolder with a CMakeLists.txt is an area of tests, named for the library (module
# part) it tests: tests/<name> tests footing::<name> (hal_hokuyo, perception_geometry,
# platform, sim_world, ...). The exceptions test no one library: core (perception/core),
# kernel (hal_v4l2 and hal_socketcan against the real kernel drivers, in one VM), fuzz
# (one clang build for every parser), rules (the module rules of cmake/), support and data.
# Without hosted builds only the portable libraries' tests are built.
file(GLOB areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area IN LISTS areas)
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    get_filename_component(area_name ${area} NAME)
    if(NOT FOOTING_BUILD_HOSTED AND NOT area_name MATCHES "^(core|locomotion_if|perception.*)$")
      continue()
    endif()
    add_subdirectory(${area})
  endif()
endforeach()

# Module purity: perception and locomotion_if may include only what their rules allow.
add_test(NAME module_includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/CheckModuleIncludes.cmake)
set_tests_properties(module_includes PROPERTIES LABELS "unit;rules")
