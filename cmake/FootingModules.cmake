# Module helpers. A module's public headers live in <module>/include/footing/<module>/ and
# reach another target only through target_link_libraries, so a module cannot include
# what it does not link. footing_check_module_deps() then refuses any link that breaks
# the dependency direction written in the top-level CMakeLists.txt.

set_property(GLOBAL PROPERTY FOOTING_MODULES "")

# footing_module(<target> <module> ALLOWED <module>... [EXTERNAL footing_dep::x...]): declare
# that library <target> belongs to <module> and may link only the listed modules (plus
# the footing_dep:: targets listed in EXTERNAL). Every library of the project must be
# declared: footing_check_module_deps() refuses one that is not.
function(footing_module target module)
  cmake_parse_arguments(ARG "" "" "ALLOWED;EXTERNAL" ${ARGN})
  set_property(TARGET ${target} PROPERTY FOOTING_MODULE ${module})
  set_property(TARGET ${target} PROPERTY FOOTING_ALLOWED "${module};${ARG_ALLOWED}")
  if(ARG_EXTERNAL)
    set_property(TARGET ${target} PROPERTY FOOTING_ALLOWED_EXTERNAL "${ARG_EXTERNAL}")
  endif()
  set_property(GLOBAL APPEND PROPERTY FOOTING_MODULES ${target})
endfunction()

# Every target defined in directory `dir` and below (imported targets and aliases are not
# in BUILDSYSTEM_TARGETS, so footing_dep:: never shows up here).
function(_footing_targets_below dir out)
  get_property(found DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    _footing_targets_below(${sub} below)
    list(APPEND found ${below})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

function(footing_check_module_deps)
  # 1. Every library is declared. footing_warnings carries compile flags only.
  _footing_targets_below(${CMAKE_SOURCE_DIR} all_targets)
  foreach(t IN LISTS all_targets)
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "^(STATIC|SHARED|MODULE|OBJECT|INTERFACE)_LIBRARY$" OR t STREQUAL "footing_warnings")
      continue()
    endif()
    get_target_property(module ${t} FOOTING_MODULE)
    if(NOT module)
      message(FATAL_ERROR "module rule: library ${t} belongs to no module: declare it with "
                          "footing_library(... MODULE m) or footing_module(${t} m ALLOWED ...)")
    endif()
  endforeach()
  # 2. Every link follows its library's declaration.
  get_property(targets GLOBAL PROPERTY FOOTING_MODULES)
  foreach(t IN LISTS targets)
    get_target_property(allowed ${t} FOOTING_ALLOWED)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(links ${t} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(links ${t} LINK_LIBRARIES)
    endif()
    if(NOT links)
      continue()
    endif()
    foreach(l IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
      if(l MATCHES "^footing_dep::" OR l STREQUAL "footing_warnings" OR l MATCHES "^\\$<")
        # External packages: each module's CMakeLists lists the ones it may use.
        get_target_property(ext ${t} FOOTING_ALLOWED_EXTERNAL)
        if(l MATCHES "^footing_dep::" AND NOT "${l}" IN_LIST ext)
          message(FATAL_ERROR "module rule: ${t} links ${l}, which its module does not allow")
        endif()
        continue()
      endif()
      if(NOT TARGET ${l})
        continue() # plain system libraries (Threads, rt): only hal/platform use them
      endif()
      get_target_property(aliased ${l} ALIASED_TARGET)
      if(aliased)
        set(l ${aliased})
      endif()
      get_target_property(dep_module ${l} FOOTING_MODULE)
      if(dep_module AND NOT dep_module IN_LIST allowed)
        message(FATAL_ERROR "module rule: ${t} (${allowed}) may not link ${l} (module ${dep_module})")
      endif()
    endforeach()
  endforeach()
endfunction()

# footing_library(<name> MODULE <module> [ALLOWED m...] [EXTERNAL footing_dep::x...]
#                 [SOURCES ...] [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# Adds library footing_<name> with alias footing::<name>; include/ is its public include dir.
function(footing_library name)
  cmake_parse_arguments(ARG "" "MODULE" "ALLOWED;EXTERNAL;SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  if(ARG_SOURCES)
    add_library(footing_${name} STATIC ${ARG_SOURCES})
    target_include_directories(footing_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(footing_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS} footing_warnings)
  else()
    add_library(footing_${name} INTERFACE)
    target_include_directories(footing_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(footing_${name} INTERFACE ${ARG_PUBLIC_LIBS})
  endif()
  add_library(footing::${name} ALIAS footing_${name})
  footing_module(footing_${name} ${ARG_MODULE} ALLOWED ${ARG_ALLOWED})
  set_property(TARGET footing_${name} PROPERTY FOOTING_ALLOWED_EXTERNAL "${ARG_EXTERNAL}")
endfunction()

# footing_add_part_tools(<part>...): adds <part>/tools/ of each part that has one, in
# hosted builds only. Tools are programs, not library code: they may use files and the
# platform helpers (footing::platform), so the module rules do not apply to them.
function(footing_add_part_tools)
  if(NOT FOOTING_BUILD_HOSTED)
    return()
  endif()
  foreach(part IN LISTS ARGN)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/tools/CMakeLists.txt)
      add_subdirectory(${part}/tools ${CMAKE_CURRENT_BINARY_DIR}/${part}-tools)
    endif()
  endforeach()
endfunction()
