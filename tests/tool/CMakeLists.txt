# footing::tool (platform/tool): run_tool(), the command line and the top-level handler
# every program shares; then every program's --help and an unknown option, run for real.
footing_add_test(tools SOURCES test_run_tool.cpp LIBS footing::tool
  LABELS tools)

# The programs are found by name (footingd, footing-*) in every folder, so a new tool is
# covered without editing this file. --help must exit 0 and print "usage: NAME"; an unknown
# option must exit 2 with "NAME: ..." naming the option on standard error (docs/tools.md).
function(footing_collect_programs dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found "")
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND t MATCHES "^footing(d|-.+)$")
      list(APPEND found ${t})
    endif()
  endforeach()
  foreach(d IN LISTS subdirs)
    footing_collect_programs(${d} sub)
    list(APPEND found ${sub})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

footing_collect_programs(${CMAKE_SOURCE_DIR} footing_programs)
if(NOT footing_programs)
  message(FATAL_ERROR "tests/tool: no program found (footingd, footing-*)")
endif()
foreach(program IN LISTS footing_programs)
  add_test(NAME tool_cli_${program}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=${program}
            "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_tool_cli.cmake)
  set_tests_properties(tool_cli_${program} PROPERTIES LABELS "unit;tools")
endforeach()
