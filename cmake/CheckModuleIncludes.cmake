# Checks the include rules that a compiler cannot: perception/ (and its core) uses no OS
# or device headers, and locomotion_if/ uses only freestanding headers. Run as a ctest:
#   cmake -DSOURCE_DIR=<repo> -P cmake/CheckModuleIncludes.cmake
# Fails listing every offending file:line.

# perception: standard C++ and Eigen/Boost only. Anything POSIX, Linux or threads is out.
set(perception_forbidden
  "^(unistd|fcntl|termios|poll|pthread|dlfcn|signal|errno|netdb|gpiod|png|turbojpeg|jpeglib)\\.h$"
  "^(sys|linux|asm|net|netinet|arpa)/"
  "^(thread|mutex|condition_variable|future|shared_mutex|semaphore|stop_token|filesystem)$"
  "^yaml-cpp/" "^footing/(hal|platform|onboard_core)/")
# locomotion_if: a small freestanding set.
set(loco_allowed
  "^(stddef|stdint|stdbool|limits|float)\\.h$"
  "^(cstddef|cstdint|climits|cfloat|limits|type_traits|new)$"
  "^footing/locomotion_if/")

set(failures "")
file(GLOB_RECURSE perception_files ${SOURCE_DIR}/perception/*.hpp ${SOURCE_DIR}/perception/*.cpp)
list(FILTER perception_files EXCLUDE REGEX "/perception/[a-z_]+/tools/")
file(GLOB_RECURSE loco_files ${SOURCE_DIR}/locomotion_if/*.hpp ${SOURCE_DIR}/locomotion_if/*.h
     ${SOURCE_DIR}/locomotion_if/*.cpp ${SOURCE_DIR}/locomotion_if/*.c)
list(FILTER loco_files EXCLUDE REGEX "/locomotion_if/(tools|hosted)/")

function(scan_includes file out_var)
  file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include")
  set(incs "")
  foreach(l IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*$" "\\1" inc "${l}")
    list(APPEND incs "${inc}")
  endforeach()
  set(${out_var} "${incs}" PARENT_SCOPE)
endfunction()

foreach(f IN LISTS perception_files)
  scan_includes(${f} incs)
  foreach(inc IN LISTS incs)
    foreach(rx IN LISTS perception_forbidden)
      if(inc MATCHES "${rx}")
        list(APPEND failures "${f}: perception may not include <${inc}>")
      endif()
    endforeach()
  endforeach()
endforeach()

foreach(f IN LISTS loco_files)
  scan_includes(${f} incs)
  foreach(inc IN LISTS incs)
    set(ok FALSE)
    foreach(rx IN LISTS loco_allowed)
      if(inc MATCHES "${rx}")
        set(ok TRUE)
      endif()
    endforeach()
    if(NOT ok)
      list(APPEND failures "${f}: locomotion_if is freestanding and may not include <${inc}>")
    endif()
  endforeach()
endforeach()

list(LENGTH perception_files np)
list(LENGTH loco_files nl)
if(failures)
  foreach(f IN LISTS failures)
    message(NOTICE "${f}")
  endforeach()
  list(LENGTH failures nf)
  message(FATAL_ERROR "module include rules broken: ${nf} include(s) above")
endif()
message(STATUS "module include rules hold: ${np} perception files, ${nl} locomotion_if files")
