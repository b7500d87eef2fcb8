footing_add_test(platform SOURCES test_image_io.cpp test_image_limits.cpp test_candump_log.cpp LIBS footing::platform)
