footing_add_test(sim_camera SOURCES test_simulated_camera.cpp LIBS footing::hal_sim_camera)
