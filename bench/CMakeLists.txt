# bench/: performance benchmarks (Google Benchmark, host only) and the HIL bench.
# Each subfolder with a CMakeLists.txt is added.
# world/ and hil/ (the simulated world and the HIL runner) in every hosted build, since
# footingd's simulated devices use them; the other parts only with FOOTING_BUILD_BENCH.
add_subdirectory(world)
add_subdirectory(hil)
if(FOOTING_BUILD_BENCH)
  file(GLOB parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(part IN LISTS parts)
    get_filename_component(name ${part} NAME)
    if(IS_DIRECTORY ${part} AND EXISTS ${part}/CMakeLists.txt AND NOT name STREQUAL "world" AND NOT name STREQUAL "hil")
      add_subdirectory(${part})
    endif()
  endforeach()
endif()
