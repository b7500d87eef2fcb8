# footing::perception_pipeline: Algorithm 1, batch and streaming, with each segmenter,
# the real intensity classifier behind its adapter, and no allocation after construction.
footing_add_test(pipeline SOURCES test_pipeline.cpp test_intensity_adapter.cpp test_no_allocation.cpp
  test_intensity_reference.cpp
  LIBS footing::perception_pipeline footing_test_alloc_counter)
