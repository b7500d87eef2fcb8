footing_add_test(hokuyo_parser SOURCES test_scip_parser.cpp LIBS footing::hal_hokuyo)
footing_add_test(hokuyo_sim SOURCES test_hokuyo_sim.cpp
  LIBS footing::hal_hokuyo footing::hal_sim footing::platform)
footing_add_test(hokuyo_replay SOURCES test_hokuyo_replay.cpp
  LIBS footing::hal_hokuyo footing::platform Threads::Threads)
