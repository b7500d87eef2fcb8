footing_add_test(config SOURCES test_config.cpp test_yaml_strict.cpp LIBS footing::platform footing_dep::yaml_cpp
  LABELS "daemon;input")
