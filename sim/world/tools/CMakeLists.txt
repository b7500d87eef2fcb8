# Tools of the simulated world. Programs, not library code: they write files and use
# the platform's image writer.
# footing-scan is the Hokuyo tool's name (hal/hokuyo/tools), so the world's scan dump is
# footing-world-scan.
foreach(tool render collect scan)
  set(name footing-${tool})
  if(tool STREQUAL "scan")
    set(name footing-world-scan)
  endif()
  add_executable(${name} footing_${tool}.cpp)
  target_link_libraries(${name} PRIVATE footing::sim_world footing::platform footing::tool footing_warnings)
endforeach()
