# libFuzzer targets, one per parser (issue 18; docs/reliability.md, "Fuzzing").
#
# The project compiler is g++, which has no libFuzzer, so each fuzzer is compiled by
# clang++ through custom commands: the harness and the parser's own sources are compiled
# with coverage and AddressSanitizer + UndefinedBehaviorSanitizer (our code is the code
# under test, so it must be instrumented); the Debian libraries it calls (yaml-cpp,
# libpng, libturbojpeg, zlib) are linked as they are (clang on Debian uses libstdc++, so
# g++-built libraries link). Needs clang 16 or later: libstdc++ 12's <expected> needs
# conditionally trivial special members (P0848), which clang 14 lacks.
#
#   ctest -L fuzz           each fuzzer 4 s from its seed corpus (tests/fuzz/seeds/<name>)
#   scripts/fuzz --help     long runs: N executions or S seconds, persistent corpus
#
# Skipped (with a status line) in cross builds, sanitizer builds (the asan preset already
# instruments everything with g++) and where no suitable clang++ is installed.

# Where the parsers live. Files move between modules (issue 13); one edit here follows them.
set(FOOTING_FUZZ_SCENE_DIR ${PROJECT_SOURCE_DIR}/sim/world CACHE INTERNAL "scene.cpp's module")
set(FOOTING_FUZZ_PIXEL_CONVERT_DIR ${PROJECT_SOURCE_DIR}/hal/pixel_format CACHE INTERNAL "pixel_convert.cpp's module")
set(FOOTING_FUZZ_CAMERA_INFO_DIR ${PROJECT_SOURCE_DIR}/platform CACHE INTERNAL "camera_info_yaml.cpp")

option(FOOTING_BUILD_FUZZERS "Build the libFuzzer targets with clang++ (host, non-sanitizer builds)" ON)
if(NOT FOOTING_BUILD_FUZZERS OR CMAKE_CROSSCOMPILING OR FOOTING_SANITIZE)
  return()
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/footing_fuzz.cmake)
if(NOT FOOTING_FUZZ_CXX)
  return()
endif()

set(src ${PROJECT_SOURCE_DIR})
set(core_inc ${src}/perception/core/include)
set(hal_inc ${src}/hal/include)
set(platform_inc ${src}/platform/include)
set(io_inc ${src}/platform/io/include)
# The guarded YAML reader, its schema layer and read_file (platform_io).
set(yaml_document_src ${src}/platform/io/src/yaml_document.cpp ${src}/platform/io/src/yaml_schema.cpp
  ${src}/platform/io/src/config_error.cpp ${src}/platform/io/src/read_file.cpp)
set(here ${CMAKE_CURRENT_SOURCE_DIR})

footing_add_fuzzer(candump
  SOURCES ${here}/fuzz_candump.cpp ${src}/platform/src/candump_log.cpp
  INCLUDES ${platform_inc} ${core_inc} ${hal_inc}
  SEEDS ${here}/seeds/candump DICT ${here}/dicts/candump.dict MAX_LEN 256)

footing_add_fuzzer(config
  SOURCES ${here}/fuzz_config.cpp ${src}/platform/src/config.cpp ${FOOTING_FUZZ_CAMERA_INFO_DIR}/src/camera_info_yaml.cpp
    ${src}/perception/geometry/src/camera_model.cpp ${yaml_document_src}
  INCLUDES ${platform_inc} ${io_inc} ${core_inc} ${hal_inc} ${src}/perception/geometry/include ${eigen_INCLUDE_DIR}
  LIBS ${yamlcpp_LIBRARY}
  SEEDS ${here}/seeds/config DICT ${here}/dicts/config.dict MAX_LEN 8192)

footing_add_fuzzer(scene
  SOURCES ${here}/fuzz_scene.cpp ${FOOTING_FUZZ_SCENE_DIR}/src/scene.cpp ${FOOTING_FUZZ_SCENE_DIR}/src/laser_model.cpp
    ${yaml_document_src}
  INCLUDES ${FOOTING_FUZZ_SCENE_DIR}/include ${io_inc} ${core_inc} ${eigen_INCLUDE_DIR}
  LIBS ${yamlcpp_LIBRARY}
  SEEDS ${here}/seeds/scene DICT ${here}/dicts/scene.dict MAX_LEN 8192)

footing_add_fuzzer(model_codec
  SOURCES ${here}/fuzz_model_codec.cpp ${src}/perception/intensity/src/model_codec.cpp ${src}/perception/core/src/framed_file.cpp
    ${src}/perception/intensity/src/distribution.cpp ${src}/perception/intensity/src/model_check.cpp
  INCLUDES ${src}/perception/intensity/include ${core_inc}
  SEEDS ${here}/seeds/model_codec MAX_LEN 16384)

footing_add_fuzzer(forest_codec
  SOURCES ${here}/fuzz_forest_codec.cpp ${src}/perception/objects/src/random_forest_codec.cpp ${src}/perception/core/src/framed_file.cpp
    ${src}/perception/objects/src/random_forest.cpp
  INCLUDES ${src}/perception/objects/include ${core_inc}
  SEEDS ${here}/seeds/forest_codec MAX_LEN 16384)

footing_add_fuzzer(saved_map
  SOURCES ${here}/fuzz_saved_map.cpp ${src}/perception/localisation/src/saved_map_codec.cpp
    ${src}/perception/localisation/src/saved_map.cpp ${src}/perception/core/src/framed_file.cpp
  INCLUDES ${src}/perception/localisation/include ${core_inc}
  SEEDS ${here}/seeds/saved_map MAX_LEN 16384)

footing_add_fuzzer(record_reader
  SOURCES ${here}/fuzz_record_reader.cpp ${src}/platform/src/record.cpp
  INCLUDES ${platform_inc} ${core_inc}
  SEEDS ${here}/seeds/record_reader MAX_LEN 16384)

footing_add_fuzzer(image_io
  SOURCES ${here}/fuzz_image_io.cpp ${src}/platform/src/image_io.cpp
  INCLUDES ${platform_inc} ${core_inc}
  LIBS ${PNG_LIBRARIES}
  SEEDS ${here}/seeds/image_io DICT ${here}/dicts/image_io.dict MAX_LEN 16384)

footing_add_fuzzer(pixel_convert
  SOURCES ${here}/fuzz_pixel_convert.cpp ${FOOTING_FUZZ_PIXEL_CONVERT_DIR}/src/pixel_convert.cpp
  INCLUDES ${FOOTING_FUZZ_PIXEL_CONVERT_DIR}/include ${hal_inc} ${core_inc}
  LIBS ${turbojpeg_LIBRARY}
  SEEDS ${here}/seeds/pixel_convert MAX_LEN 16384)

footing_add_fuzzer(can_receiver
  SOURCES ${here}/fuzz_can_receiver.cpp ${src}/locomotion_if/src/receiver.cpp ${src}/locomotion_if/src/codec.cpp
    ${src}/locomotion_if/src/crc8.cpp
  INCLUDES ${src}/locomotion_if/include
  SEEDS ${here}/seeds/can_receiver MAX_LEN 4096)

footing_add_fuzzer(camera_info
  SOURCES ${here}/fuzz_camera_info.cpp ${FOOTING_FUZZ_CAMERA_INFO_DIR}/src/camera_info_yaml.cpp
    ${src}/perception/geometry/src/camera_model.cpp ${yaml_document_src}
  INCLUDES ${FOOTING_FUZZ_CAMERA_INFO_DIR}/include ${io_inc} ${src}/perception/geometry/include ${core_inc} ${eigen_INCLUDE_DIR}
  LIBS ${yamlcpp_LIBRARY}
  SEEDS ${here}/seeds/camera_info DICT ${here}/dicts/config.dict MAX_LEN 4096)

footing_fuzz_manifest()
