footing_add_test(tilt SOURCES test_tilt.cpp LIBS footing::hal_tilt footing::hal_sim)
