# footing::sim_devices (sim/devices): the simulated Hokuyo's link transport fed by the
# world range source, read by the real HokuyoScanner. Where the bench is built (host
# presets; FOOTING_BUILD_BENCH is off in asan and cross).
if(FOOTING_BUILD_BENCH AND TARGET footing_sim_devices)
  footing_add_test(hil SOURCES test_sim_link.cpp test_world_range_source.cpp LIBS footing::sim_devices)
endif()
