footing_add_test(gpio SOURCES test_gpio.cpp LIBS footing::hal_gpio footing::hal_sim)
