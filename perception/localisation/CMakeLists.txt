# footing::perception_localisation (issue 19; seed 003, chapter 6.5): semantic Monte-Carlo
# localisation on a map saved from an earlier run. SavedMap (a fixed grid of elevation,
# its variance, terrain-class probabilities; built from the terrain map's window) and its
# file (versioned, checksummed bytes); ParticleFilter with paper 003's weight
# kappa w_terrain + (1 - kappa) w_height, the odometry motion model and low-variance
# resampling. RouteMap (the terrain map's windows pasted into a map of a whole route) and the
# filter's observation from the live terrain map. Pure computation; every buffer is allocated at construction
# (docs/localisation.md).
footing_library(perception_localisation MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen footing_dep::boost
  SOURCES
    src/saved_map.cpp
    src/saved_map_from_terrain.cpp
    src/saved_map_codec.cpp
    src/particle_filter.cpp
    src/route_map.cpp
    src/terrain_observation.cpp
  # Boost is public: the filter's header holds its Boost.Random generator.
  PUBLIC_LIBS footing::core footing::perception_mapping footing_dep::eigen footing_dep::boost)
