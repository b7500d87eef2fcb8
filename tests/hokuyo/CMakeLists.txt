footing_add_test(hokuyo_parser SOURCES test_scip_parser.cpp LIBS footing::hal_hokuyo)
