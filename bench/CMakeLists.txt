# bench/: performance benchmarks (Google Benchmark, host only) and the HIL bench.
# Each subfolder with a CMakeLists.txt is added.
file(GLOB parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(part IN LISTS parts)
  if(IS_DIRECTORY ${part} AND EXISTS ${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
