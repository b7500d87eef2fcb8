# Intensity tools (hosted builds only): footing-train, footing-classify and
# footing-make-readings, plus the CSV reader, plot, summary CSV and progress bar they share (a
# library so tests and benchmarks can use them too).
add_library(footing_intensity_tool_support STATIC
  csv.cpp readings.cpp progress.cpp plot.cpp files.cpp summary.cpp synthetic.cpp)
target_include_directories(footing_intensity_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(footing_intensity_tool_support PUBLIC footing::perception_intensity footing::core
  PRIVATE footing_warnings)
# Tool code: library code may not link it (only tools, benchmarks and tests).
footing_module(footing_intensity_tool_support tools ALLOWED core perception)

foreach(tool train classify make_readings)
  string(REPLACE "_" "-" exe footing-${tool})
  add_executable(${exe} footing_${tool}.cpp)
  target_link_libraries(${exe} PRIVATE footing_intensity_tool_support footing::platform footing::tool footing_warnings)
endforeach()
