# Tools of the simulated world. Programs, not library code: they write files and use
# the platform's image writer.
foreach(tool render collect scan)
  add_executable(footing-${tool} footing_${tool}.cpp)
  target_link_libraries(footing-${tool} PRIVATE footing::bench_world footing::platform footing_warnings)
endforeach()
