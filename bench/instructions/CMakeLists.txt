# Instruction counts per segmented frame, frame decode and scan under callgrind (issue #17;
# run_instruction_budget.py, docs/segmentation.md "Instruction budget"). valgrind is too
# slow for ctest: the test checks only the reader of callgrind's output format.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME instruction_budget_parser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_callgrind_reader.py)
  set_tests_properties(instruction_budget_parser PROPERTIES LABELS "bench")
endif()
