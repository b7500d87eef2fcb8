# Hokuyo SCIP 2.0 driver. The parser layer (scip_codec, scip_parser) is pure and also
# built by clang++ for the libFuzzer target (tests/hal_hokuyo/fuzz).
footing_library(hal_hokuyo MODULE hal ALLOWED core
  SOURCES
    src/scip_codec.cpp
    src/scip_parser.cpp
    src/sensor_info.cpp
    src/time_sync.cpp
    src/transport.cpp
    src/hokuyo_scanner.cpp
  PUBLIC_LIBS footing::hal_interfaces)
