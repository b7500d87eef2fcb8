# footing_intensity_tool_support (perception/intensity/tools, module tools): the tools'
# CSV and readings files, the Fig. 2 plot and summary CSV, and footing-train built on it. Hosted builds only (tools are
# not built otherwise).
if(TARGET footing_intensity_tool_support)
  footing_add_test(intensity_tools SOURCES test_tools.cpp test_plot_summary.cpp LIBS footing_intensity_tool_support)
endif()

# footing-train refuses a model too thin to classify (one row; a sparse set).
if(TARGET footing-train)
  add_test(NAME intensity_train_too_thin
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/footing_train_thin.sh $<TARGET_FILE:footing-train>
      ${CMAKE_CURRENT_BINARY_DIR}/train_thin ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(intensity_train_too_thin PROPERTIES LABELS "unit;tools")
endif()
