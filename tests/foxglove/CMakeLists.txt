# footing::foxglove: the MCAP writer's byte layout and the Foxglove JSON encoders.
# The same files read by Foxglove's own reader (@mcap/core): tests/js/mcap, ctest
# foxglove_mcap_js (skipped with a message when node or the npm packages are missing).
footing_add_test(foxglove SOURCES test_mcap_writer.cpp test_messages.cpp
  LIBS footing::foxglove footing::locomotion_if footing_dep::boost LABELS viewer)
