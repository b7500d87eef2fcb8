# platform/foxglove: Footing's streams as Foxglove messages (JSON encoding, Foxglove's
# well-known schemas) and a streaming MCAP writer. Pure encoding: bytes out, no devices,
# no threads, no clock. footing-export writes recordings as MCAP with it; a live
# Foxglove WebSocket server sends the same channels and bytes (docs/visualisation.md).
footing_library(foxglove MODULE platform
  ALLOWED core locomotion_if
  EXTERNAL footing_dep::turbojpeg footing_dep::boost
  SOURCES src/json_out.cpp src/schemas.cpp src/messages.cpp src/jpeg_encoder.cpp src/mcap_writer.cpp
  PUBLIC_LIBS footing::core footing_dep::boost
  PRIVATE_LIBS footing::locomotion_if footing_dep::turbojpeg)
