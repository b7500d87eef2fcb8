# footing::perception_pipeline: Algorithm 1 of paper 002 (segments -> points per segment ->
# segment classifier -> labels), in batch and streaming form, and the adapter to the
# intensity classifiers.
footing_library(perception_pipeline MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::eigen
  SOURCES
    src/batch.cpp
    src/intensity_reference.cpp
    src/streaming.cpp
  PUBLIC_LIBS footing::core footing::perception_geometry footing::perception_segmentation
              footing::perception_intensity footing_dep::eigen)
