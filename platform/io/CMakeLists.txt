# platform/io: reading files from outside the process, the guarded way (size caps before
# reading, one YAML document, errors with line:column). A module of its own below
# platform, so that the simulator (sim/), which may not link platform, reads its scene
# files with the same checks as the daemon reads its configuration.
footing_library(platform_io MODULE platform_io
  ALLOWED core
  EXTERNAL footing_dep::yaml_cpp
  SOURCES src/yaml_document.cpp
  PUBLIC_LIBS footing::core footing_dep::yaml_cpp)
