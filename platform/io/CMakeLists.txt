# platform/io: reading files from outside the process, the guarded way: read_file (size
# caps before reading), one YAML document (yaml_document), and the schema layer over it
# (yaml_schema: typed keys, ranges, every error at once with file:line:column and key
# path). A module of its own below platform, so that the simulator (sim/), which may not
# link platform, reads its scene files with the same checks and errors as the daemon
# reads its configuration.
footing_library(platform_io MODULE platform_io
  ALLOWED core
  EXTERNAL footing_dep::yaml_cpp
  SOURCES src/read_file.cpp src/yaml_document.cpp src/yaml_schema.cpp src/config_error.cpp
  PUBLIC_LIBS footing::core footing_dep::yaml_cpp)
