# What every benchmark program shares: the thread-CPU timer and the ratio-to-baseline
# counters (header-only). Link footing_bench_common.
add_library(footing_bench_common INTERFACE)
target_include_directories(footing_bench_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
footing_module(footing_bench_common bench ALLOWED core)
