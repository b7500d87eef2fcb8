# footing_incidence_harness (bench/intensity, module bench): the incidence experiment's
# harness and its program. Hosted builds only.
if(TARGET footing_incidence_harness)
  footing_add_test(intensity_incidence SOURCES test_incidence_harness.cpp LIBS footing_incidence_harness)
endif()
if(TARGET footing-incidence-experiment)
  add_test(NAME intensity_incidence_tool_help COMMAND footing-incidence-experiment --help)
  set_tests_properties(intensity_incidence_tool_help PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "usage: footing-incidence-experiment")
  add_test(NAME intensity_incidence_tool_missing_file
    COMMAND footing-incidence-experiment --train ${CMAKE_CURRENT_BINARY_DIR}/no_such.csv --test x.csv)
  set_tests_properties(intensity_incidence_tool_missing_file PROPERTIES LABELS "unit;bench"
    PASS_REGULAR_EXPRESSION "no_such.csv: cannot open for reading")
endif()
