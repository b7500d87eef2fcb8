# footing::perception_objects (issue 19; seed 003, chapter 6): the object classifier's
# random forest, its model file (versioned, checksummed bytes) and its allocation-free
# evaluator; the forest is trained by sklearn in tools/footing_train_objects.py. Pure
# computation; every buffer is allocated at construction.
footing_library(perception_objects MODULE perception
  ALLOWED core
  EXTERNAL footing_dep::boost
  SOURCES
    src/random_forest.cpp
    src/random_forest_codec.cpp
  PUBLIC_LIBS footing::core
  PRIVATE_LIBS footing_dep::boost)
