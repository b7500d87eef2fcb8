footing_add_test(platform SOURCES test_image_io.cpp LIBS footing::platform)
