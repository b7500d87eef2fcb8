# The simulated world of the simulator (sim/world): built in every hosted build, tested
# where the bench is (FOOTING_BUILD_BENCH: not in the asan and cross presets).
if(FOOTING_BUILD_BENCH AND TARGET footing_sim_world)
  footing_add_test(world
    SOURCES test_scene.cpp test_builtin_scenarios.cpp test_obstacle_cast.cpp test_vegetation.cpp test_identity.cpp test_geometry_scenarios.cpp test_relief_cast.cpp test_truth.cpp test_raycast.cpp test_laser.cpp test_camera.cpp test_collect.cpp test_objects.cpp
    LIBS footing::sim_world footing::platform
    LABELS bench)
endif()

# The tools: usage, a bad scenario's message, a small collection.
if(FOOTING_BUILD_BENCH AND TARGET footing_sim_world)
  add_test(NAME world_tool_help COMMAND $<TARGET_FILE:footing-collect> --help)
  set_tests_properties(world_tool_help PROPERTIES LABELS "unit;bench" PASS_REGULAR_EXPRESSION "usage: footing-collect")
  add_test(NAME world_tool_bad_scenario
    COMMAND $<TARGET_FILE:footing-render> --scenario no_such_scene --out ${CMAKE_CURRENT_BINARY_DIR}/x.png)
  set_tests_properties(world_tool_bad_scenario PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "no built-in scenario 'no_such_scene' \\(built-in: sidewalk1, sidewalk2, outdoor1, outdoor2, outdoor3, kerb_road, park_ditch, step_ramp, park_edge, hedge_path, meadow_posts, object_park, object_street\\)")
  add_test(NAME world_tool_collect
    COMMAND $<TARGET_FILE:footing-collect> --scenario sidewalk1 --per-material 600
            --out ${CMAKE_CURRENT_BINARY_DIR}/world_readings.csv)
  set_tests_properties(world_tool_collect PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "metal +600 readings")
  # Issue 14's truth tool: park_ditch's ditch is a gap 0.3 m deep.
  add_test(NAME world_tool_truth_help COMMAND $<TARGET_FILE:footing-world-truth> --help)
  set_tests_properties(world_tool_truth_help PROPERTIES LABELS "unit;bench" PASS_REGULAR_EXPRESSION "usage: footing-world-truth")
  add_test(NAME world_tool_truth
    COMMAND $<TARGET_FILE:footing-world-truth> --scenario park_ditch --cell 0.1
            --features ${CMAKE_CURRENT_BINARY_DIR}/park_ditch_features.csv)
  set_tests_properties(world_tool_truth PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "gap  relief\\[0\\] \\(7.70, -15.00\\)-\\(8.30, 15.00\\) depth 0.300 m, width 0.60 m")
endif()

# Issue 15's per-return truth: park_edge's hidden rock (obstacles[0]) is reached through the grass.
if(FOOTING_BUILD_BENCH AND TARGET footing_sim_world)
  add_test(NAME world_tool_truth_returns
    COMMAND $<TARGET_FILE:footing-world-truth> --scenario park_edge --from 18 --seconds 4
            --returns ${CMAKE_CURRENT_BINARY_DIR}/park_edge_returns.csv)
  set_tests_properties(world_tool_truth_returns PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "hard obstacles\\[0\\] rock +[1-9][0-9]* returns.*soft vegetation\\[1\\] grass")
endif()

# Issue 18's scene input limits: in every hosted build, so the asan preset runs them.
if(TARGET footing_sim_world)
  footing_add_test(world_input SOURCES test_scene_limits.cpp test_relief_scene.cpp LIBS footing::sim_world LABELS "input")
endif()

# Issue 19's per-return object class: object_park's first wooden bench (obstacles[13]) seen from
# the path, its returns counted as bench.
if(FOOTING_BUILD_BENCH AND TARGET footing_sim_world)
  add_test(NAME world_tool_truth_objects
    COMMAND $<TARGET_FILE:footing-world-truth> --scenario object_park --from 14 --seconds 3
            --returns ${CMAKE_CURRENT_BINARY_DIR}/object_park_returns.csv)
  set_tests_properties(world_tool_truth_objects PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "class bench +[1-9][0-9]* returns.*hard obstacles\\[13\\] bench +[1-9][0-9]* returns")
endif()
