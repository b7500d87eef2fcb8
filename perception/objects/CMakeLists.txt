# footing::perception_objects (issue 19; seed 003, chapter 6): the objects of a tilt sweep.
# Euclidean clustering of the non-ground returns (an exact cell grid, or nanoflann's k-d
# tree), a PCA box per cluster and per-cluster features; the object classifier's random
# forest, its model file (versioned, checksummed bytes) and its allocation-free evaluator
# (trained by sklearn in tools/footing_train_objects.py). Pure computation; every buffer is
# allocated at construction (docs/objects.md: what nanoflann's tree build allocates).
footing_library(perception_objects MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen footing_dep::nanoflann footing_dep::boost
  SOURCES
    src/euclidean_clusters.cpp
    src/object_features.cpp
    src/random_forest.cpp
    src/random_forest_codec.cpp
  PUBLIC_LIBS footing::core footing::perception_obstacles footing_dep::eigen
  PRIVATE_LIBS footing_dep::nanoflann footing_dep::boost)
