footing_add_test(intensity SOURCES test_distribution.cpp test_train.cpp test_model_codec.cpp test_classifier.cpp alloc_counter.cpp
  LIBS footing::perception_intensity footing_dep::boost)
