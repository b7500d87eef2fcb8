footing_add_test(segmentation SOURCES test_felzenszwalb.cpp
  LIBS footing::perception_segmentation)
