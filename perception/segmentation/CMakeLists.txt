# footing::perception_segmentation: Felzenszwalb colour regions on RGB8 images and the
# paper's four point-cloud segmenters (Laser, Intensity, Cloud, Color).
footing_library(perception_segmentation MODULE perception
  ALLOWED core
  SOURCES
    src/felzenszwalb.cpp
    src/gaussian_smoothing.cpp
    src/point_segmenters.cpp
  PUBLIC_LIBS footing::core)
# The pixel loops (smoothing, edge weights) need GCC's loop vectoriser, which -O2 in
# GCC 12 runs only with its very-cheap cost model: build these hot files at -O3. They
# never read errno, so sqrt need not set it (which would stop vectorisation).
set_source_files_properties(src/felzenszwalb.cpp src/gaussian_smoothing.cpp
  PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>;-fno-math-errno")
