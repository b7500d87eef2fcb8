# The module rules must be able to fail: each fixture breaks one rule and the test
# passes only if the check refuses it.
add_test(NAME module_rules_refuse_bad_link
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/bad_link -B ${CMAKE_CURRENT_BINARY_DIR}/bad_link
          -DFOOTING_CMAKE_DIR=${CMAKE_SOURCE_DIR}/cmake)
set_tests_properties(module_rules_refuse_bad_link PROPERTIES LABELS "unit;rules"
  PASS_REGULAR_EXPRESSION "module rule: footing_perception_x \\(perception;core\\) may not link footing_hal_y")

add_test(NAME module_rules_refuse_undeclared_library
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/undeclared_library
          -B ${CMAKE_CURRENT_BINARY_DIR}/undeclared_library -DFOOTING_CMAKE_DIR=${CMAKE_SOURCE_DIR}/cmake)
set_tests_properties(module_rules_refuse_undeclared_library PROPERTIES LABELS "unit;rules"
  PASS_REGULAR_EXPRESSION "module rule: library footing_stray belongs to no module")

add_test(NAME module_rules_refuse_bad_include
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/bad_includes -P ${CMAKE_SOURCE_DIR}/cmake/CheckModuleIncludes.cmake)
set_tests_properties(module_rules_refuse_bad_include PROPERTIES LABELS "unit;rules"
  PASS_REGULAR_EXPRESSION "perception may not include <unistd.h>.*locomotion_if is freestanding and may not include <vector>")
