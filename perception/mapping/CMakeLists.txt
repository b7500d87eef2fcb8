# footing::perception_mapping: the terrain maps labelled points are written into, in the
# odometry frame, and what the gait selector is told from them. TerrainGrid keeps the
# latest label per cell (what footingd uses today); TerrainMap (issue 14) fuses height
# with uncertainty, class evidence over time and space (Potts CRF) and negotiability.
footing_library(perception_mapping MODULE perception ALLOWED core EXTERNAL footing_dep::eigen
  SOURCES src/terrain_grid.cpp src/height_noise.cpp src/potts_crf.cpp src/terrain_map.cpp src/map_readout.cpp
  PUBLIC_LIBS footing::core footing_dep::eigen)
