# footing-export: a recording as an MCAP file for Foxglove (docs/visualisation.md). A
# program, not a library: it replays through footingd's composition root and writes
# with platform/foxglove.
add_executable(footing-export footing_export.cpp mcap_export.cpp)
target_link_libraries(footing-export PRIVATE footing::daemon footing::foxglove footing::platform footing::tool
  footing_dep::eigen footing_warnings)
