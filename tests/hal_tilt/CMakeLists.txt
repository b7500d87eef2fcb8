footing_add_test(sysfs_tilt_unit SOURCES test_sysfs_tilt_unit.cpp LIBS footing::hal_tilt footing::hal_sim)
