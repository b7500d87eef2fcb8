# footing::core: the types every module shares (scan, cloud, image, classes, errors,
# clock), the terrain palette and the legend pictures of labels get (bitmap_font,
# terrain_legend), the shared frame of the binary files (framed_file). Pure C++23, no OS
# headers.
footing_library(core MODULE core EXTERNAL footing_dep::boost
  SOURCES src/core.cpp src/bitmap_font.cpp src/terrain_legend.cpp src/framed_file.cpp
  PRIVATE_LIBS footing_dep::boost)
