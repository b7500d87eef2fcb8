# footing::perception_obstacles (issue 15): the ground of each sweep (RANSAC plane seeded
# from the previous sweep's, optional local planes on a grid of patches) and paper 001's
# per-point features on the tilted laser's scan matrix, the input of the soft/hard
# obstacle classifier, and that classifier: the model (versioned, checksummed bytes) and
# LIBSVM's decision functions evaluated in memory (LIBSVM itself is only in the training
# tool, tools/). Pure computation; every buffer is allocated at construction.
footing_library(perception_obstacles MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen footing_dep::boost
  SOURCES
    src/ground_plane.cpp
    src/point_features.cpp
    src/obstacle_model.cpp
    src/obstacle_classifier.cpp
  PUBLIC_LIBS footing::core footing::perception_segmentation footing_dep::eigen
  PRIVATE_LIBS footing_dep::boost)
