# footing::perception_obstacles (issue 15): the ground of each sweep (RANSAC plane seeded
# from the previous sweep's, optional local planes on a grid of patches) and paper 001's
# per-point features on the tilted laser's scan matrix, the input of the soft/hard
# obstacle classifier. Pure computation; every buffer is allocated at construction.
footing_library(perception_obstacles MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen
  SOURCES
    src/ground_plane.cpp
    src/point_features.cpp
  PUBLIC_LIBS footing::core footing::perception_segmentation footing_dep::eigen)
