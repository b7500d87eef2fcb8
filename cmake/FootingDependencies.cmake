# Finds the Debian packages Footing builds against (docs/dependencies.md says why each
# one is there) and exposes each as an imported target with a footing_dep:: name.
# Native and cross builds find them the same way: the toolchain file sets the find-root
# modes and the multiarch library directory, so a cross build only sees target libraries.

function(footing_header_only_dep name header)
  find_path(${name}_INCLUDE_DIR ${header} PATH_SUFFIXES ${ARGN} REQUIRED)
  add_library(footing_dep::${name} INTERFACE IMPORTED GLOBAL)
  target_include_directories(footing_dep::${name} SYSTEM INTERFACE ${${name}_INCLUDE_DIR})
endfunction()

# Header-only, architecture-independent packages.
footing_header_only_dep(eigen Eigen/Core eigen3)      # libeigen3-dev
footing_header_only_dep(boost boost/version.hpp)     # libboost-dev (math, container, lockfree)
footing_header_only_dep(catch2 catch2/catch.hpp)     # catch2 2.13
footing_header_only_dep(cli11 CLI/CLI.hpp)           # libcli11-dev: the tools' command lines
footing_header_only_dep(nanoflann nanoflann.hpp)     # libnanoflann-dev: k-d tree (perception/objects)

if(FOOTING_BUILD_HOSTED)
  find_package(PNG REQUIRED)                           # libpng-dev
  add_library(footing_dep::png ALIAS PNG::PNG)

  find_path(turbojpeg_INCLUDE_DIR turbojpeg.h REQUIRED) # libturbojpeg0-dev
  find_library(turbojpeg_LIBRARY turbojpeg REQUIRED)
  add_library(footing_dep::turbojpeg UNKNOWN IMPORTED GLOBAL)
  set_target_properties(footing_dep::turbojpeg PROPERTIES
    IMPORTED_LOCATION ${turbojpeg_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${turbojpeg_INCLUDE_DIR})

  find_path(gpiod_INCLUDE_DIR gpiod.h REQUIRED)         # libgpiod-dev (1.6 API)
  find_library(gpiod_LIBRARY gpiod REQUIRED)
  add_library(footing_dep::gpiod UNKNOWN IMPORTED GLOBAL)
  set_target_properties(footing_dep::gpiod PROPERTIES
    IMPORTED_LOCATION ${gpiod_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${gpiod_INCLUDE_DIR})

  # libyaml-cpp-dev. Its -dev package cannot be co-installed for two architectures in
  # bookworm, so a cross build takes the host's headers (they are architecture-free) and
  # links the target's runtime library libyaml-cpp0.7 by its file name.
  find_path(yamlcpp_INCLUDE_DIR yaml-cpp/yaml.h REQUIRED)
  find_library(yamlcpp_LIBRARY NAMES yaml-cpp libyaml-cpp.so.0.7 REQUIRED)
  add_library(footing_dep::yaml_cpp UNKNOWN IMPORTED GLOBAL)
  set_target_properties(footing_dep::yaml_cpp PROPERTIES IMPORTED_LOCATION ${yamlcpp_LIBRARY})
  target_include_directories(footing_dep::yaml_cpp SYSTEM INTERFACE ${yamlcpp_INCLUDE_DIR})

  find_package(Threads REQUIRED)

  if(NOT CMAKE_CROSSCOMPILING)
    find_package(benchmark CONFIG)                     # libbenchmark-dev (host benchmarks)
    # libsvm-dev: trains the soft/hard obstacle classifier (footing-train-obstacles, host
    # tools only; the robot evaluates the copied model without it).
    find_path(svm_INCLUDE_DIR libsvm/svm.h REQUIRED)
    find_library(svm_LIBRARY svm REQUIRED)
    add_library(footing_dep::svm UNKNOWN IMPORTED GLOBAL)
    set_target_properties(footing_dep::svm PROPERTIES IMPORTED_LOCATION ${svm_LIBRARY})
    target_include_directories(footing_dep::svm SYSTEM INTERFACE ${svm_INCLUDE_DIR})
  endif()

  # A cross build must never link an x86 library: refuse the configuration if one slipped in.
  if(CMAKE_CROSSCOMPILING)
    foreach(lib PNG_LIBRARY_RELEASE PNG_LIBRARY turbojpeg_LIBRARY gpiod_LIBRARY yamlcpp_LIBRARY)
      if(DEFINED ${lib} AND "${${lib}}" MATCHES "x86_64|i386")
        message(FATAL_ERROR "cross build found a host library: ${lib}=${${lib}}")
      endif()
    endforeach()
  endif()
endif()
