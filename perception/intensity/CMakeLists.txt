# footing::perception_intensity: the distance-binned intensity model (fits, training,
# model files as bytes) and the point/segment classifiers. Pure computation.
footing_library(perception_intensity MODULE perception ALLOWED core
  EXTERNAL footing_dep::eigen footing_dep::boost
  SOURCES src/distribution.cpp src/train.cpp src/model_codec.cpp src/model_check.cpp src/classifier.cpp
  PUBLIC_LIBS footing::core PRIVATE_LIBS footing_dep::boost)
