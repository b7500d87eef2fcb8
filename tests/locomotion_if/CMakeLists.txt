footing_add_test(locomotion_if SOURCES test_crc8.cpp LIBS footing::locomotion_if)
