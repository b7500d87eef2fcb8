footing_add_test(sim_can SOURCES test_sim_can_bus.cpp LIBS footing::hal_sim_can)
