# The on-board terrain pipeline (platform/onboard_core) on its own: a simulated clock, a
# synthetic scene and a recording FrameSink, no devices and no composition root.
footing_add_test(onboard_core SOURCES test_onboard_core.cpp test_terrain_map_wiring.cpp
  LIBS footing::onboard_core footing_test_alloc_counter LABELS pipeline)
# The robot's abilities, one robot in three places: the terrain map, the gait selector and
# the simulator's ground truth (and the configuration's defaults). The simulator is not in
# every preset.
if(TARGET footing_sim_world)
  footing_add_test(robot_ability SOURCES test_robot_ability.cpp
    LIBS footing::platform footing::perception_mapping footing::locomotion_if footing::sim_world LABELS pipeline)
endif()
