# footing::perception_mapping: the terrain map that labelled points are written into, in
# the odometry frame, and what the gait selector is told from it (zones, next change).
footing_library(perception_mapping MODULE perception ALLOWED core EXTERNAL footing_dep::eigen
  SOURCES src/terrain_grid.cpp
  PUBLIC_LIBS footing::core footing_dep::eigen)
