# footing::core: the types every module shares (scan, cloud, image, classes, errors,
# clock). Pure C++23, no OS headers.
footing_library(core MODULE core SOURCES src/core.cpp)
