# bench/: performance benchmarks (Google Benchmark, host only) and the HIL bench, which
# scores the on-board pipeline on the simulator (sim/). Nothing links bench code.
# hil/ (the HIL runner) is in every build that has the simulator; the other parts only
# with FOOTING_BUILD_BENCH. Each subfolder with a CMakeLists.txt is added.
add_subdirectory(hil)
if(FOOTING_BUILD_BENCH)
  file(GLOB parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(part IN LISTS parts)
    get_filename_component(name ${part} NAME)
    if(IS_DIRECTORY ${part} AND EXISTS ${part}/CMakeLists.txt AND NOT name STREQUAL "hil")
      add_subdirectory(${part})
    endif()
  endforeach()
endif()
