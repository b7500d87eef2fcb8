# Tools of the simulated world. Programs, not library code: they write files and use
# the platform's image writer. Each footing-<name> is built from footing_<name>.cpp;
# the world's scan dump is footing-world-scan (footing-scan is the Hokuyo tool,
# hal/hokuyo/tools).
foreach(tool render collect world-scan world-truth)
  set(name footing-${tool})
  string(REPLACE "-" "_" source footing_${tool}.cpp)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE footing::sim_world footing::platform footing::tool footing_warnings)
endforeach()
