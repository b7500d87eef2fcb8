# Warning flags for every Footing target. Third-party headers come in as SYSTEM includes,
# so these apply to our code only.
add_library(footing_warnings INTERFACE)
target_compile_options(footing_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wdouble-promotion
  -Wnull-dereference -Wimplicit-fallthrough
  $<$<BOOL:${FOOTING_WERROR}>:-Werror>)
