footing_add_test(tilt_model SOURCES test_tilt_model.cpp LIBS footing::perception_tilt)
