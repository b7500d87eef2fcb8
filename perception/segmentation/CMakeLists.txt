# footing::perception_segmentation: Felzenszwalb colour regions on RGB8 images and the
# paper's four point-cloud segmenters (Laser, Intensity, Cloud, Color).
footing_library(perception_segmentation MODULE perception
  ALLOWED core
  SOURCES
    src/felzenszwalb.cpp
    src/gaussian_smoothing.cpp
  PUBLIC_LIBS footing::core)
