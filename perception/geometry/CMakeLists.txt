# footing::perception_geometry: camera model (pinhole + plumb_bob), tilted-laser points,
# projection of points into the image with occlusion handling.
footing_library(perception_geometry MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen
  SOURCES
    src/camera_model.cpp
    src/projection.cpp
    src/tilted_laser.cpp
  PUBLIC_LIBS footing::core footing_dep::eigen)
