# bench/localisation's route protocol (issue 19): one run localised on another run's map
# with drifting odometry, the part of an observation a test uses, and the kept run files.
# On the synthetic site of tests/perception_localisation (no simulation: fast). Where the
# bench is built (host presets).
if(FOOTING_BUILD_BENCH AND TARGET footing_route_protocol)
  footing_add_test(route_protocol SOURCES test_route_protocol.cpp LIBS footing_route_protocol)
  target_include_directories(test_route_protocol PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception_localisation)
endif()
