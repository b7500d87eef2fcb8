# footing::perception_objects (issue 19): the objects of a tilt sweep. Euclidean
# clustering of the non-ground returns (nanoflann's k-d tree, or an exact voxel hash), a
# PCA box per cluster and per-cluster features. Pure computation; every buffer is
# allocated at construction (docs/objects.md: what nanoflann's tree build allocates).
footing_library(perception_objects MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen footing_dep::nanoflann
  SOURCES
    src/euclidean_clusters.cpp
    src/object_features.cpp
  PUBLIC_LIBS footing::core footing::perception_obstacles footing_dep::eigen
  PRIVATE_LIBS footing_dep::nanoflann)
