# footing::tool: what every program's main() shares (header-only): the CLI11 command
# line and the one top-level handler that turns a usage error into exit 2 and any
# escaped exception into a message and exit 1 (docs/tools.md).
footing_library(tool MODULE platform
  EXTERNAL footing_dep::cli11
  PUBLIC_LIBS footing_dep::cli11)
