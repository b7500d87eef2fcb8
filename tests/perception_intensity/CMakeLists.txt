footing_add_test(intensity SOURCES test_distribution.cpp test_train.cpp test_model_codec.cpp test_model_check.cpp test_classifier.cpp alloc_counter.cpp
  LIBS footing::perception_intensity footing_dep::boost)
# The header-only sampler shared with the tools' synthetic readings (tools/draw.hpp); the
# tools themselves are not linked (they are not built in cross builds).
target_include_directories(test_intensity PRIVATE ${CMAKE_SOURCE_DIR}/perception/intensity/tools)

# The tools' CSV reader exists only in hosted builds (tools are not built otherwise).
if(TARGET footing_intensity_tool_support)
  footing_add_test(intensity_tools SOURCES test_tools.cpp LIBS footing_intensity_tool_support)
endif()

# The incidence experiment's harness (bench/intensity), hosted builds only.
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

# footing-train refuses a model too thin to classify (one row; a sparse set).
if(TARGET footing-train)
  add_test(NAME intensity_train_too_thin
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/footing_train_thin.sh $<TARGET_FILE:footing-train>
      ${CMAKE_CURRENT_BINARY_DIR}/train_thin ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(intensity_train_too_thin PROPERTIES LABELS "unit;tools")
endif()
