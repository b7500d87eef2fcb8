footing_add_test(config SOURCES test_config.cpp LIBS footing::platform LABELS daemon)
