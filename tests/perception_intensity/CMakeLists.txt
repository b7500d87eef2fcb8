# footing::perception_intensity: distributions, training, the model codec and its checks,
# the classifier (and that it allocates nothing).
footing_add_test(intensity SOURCES test_distribution.cpp test_train.cpp test_model_codec.cpp test_model_check.cpp test_classifier.cpp
  LIBS footing::perception_intensity footing_dep::boost footing_test_alloc_counter)
# The header-only sampler shared with the tools' synthetic readings (tools/draw.hpp); the
# tools themselves are not linked (they are not built in cross builds).
target_include_directories(test_intensity PRIVATE ${CMAKE_SOURCE_DIR}/perception/intensity/tools)
