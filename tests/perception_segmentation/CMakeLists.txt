footing_add_test(segmentation SOURCES test_felzenszwalb.cpp test_felzenszwalb_scale.cpp test_felzenszwalb_bands.cpp test_felzenszwalb_threads.cpp
  test_point_segmenters.cpp
  LIBS footing::perception_segmentation)

# Agreement with scikit-image's felzenszwalb on two of its sample photos (host only: the
# peer is a host Python package). The full comparison with timings is the bench script.
if(NOT CMAKE_CROSSCOMPILING AND TARGET footing-segment)
  find_program(FOOTING_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(FOOTING_PYTHON3)
    add_test(NAME segmentation_skimage_agreement
      COMMAND ${FOOTING_PYTHON3} ${CMAKE_SOURCE_DIR}/bench/segmentation/compare_felzenszwalb.py
              $<TARGET_FILE:footing-segment> --quick --repeat 1 --max-vi 0.05 --threads 2)
    set_tests_properties(segmentation_skimage_agreement PROPERTIES LABELS "peer" SKIP_RETURN_CODE 77)
  endif()
endif()
