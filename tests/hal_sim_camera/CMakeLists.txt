footing_add_test(sim_camera SOURCES test_sim_camera.cpp LIBS footing::hal_sim_camera)
