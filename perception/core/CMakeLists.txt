# footing::core: the types every module shares (scan, cloud, image, classes, errors,
# clock), the terrain palette and the legend pictures of labels get (bitmap_font,
# terrain_legend). Pure C++23, no OS headers.
footing_library(core MODULE core SOURCES src/core.cpp src/bitmap_font.cpp src/terrain_legend.cpp)
