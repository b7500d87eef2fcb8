# Benchmarks of segmentation and Algorithm 1 (host only). bench_segmentation reports every
# time also as a ratio against a comparison-sort Felzenszwalb measured in the same run.
# compare_felzenszwalb.py compares footing-segment with scikit-image and OpenCV.
if(TARGET benchmark::benchmark)
  add_executable(bench_segmentation bench_segmentation.cpp)
  target_link_libraries(bench_segmentation PRIVATE footing::perception_pipeline footing::platform
    benchmark::benchmark footing_bench_common footing_warnings)
endif()
