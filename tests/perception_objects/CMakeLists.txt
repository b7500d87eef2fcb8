footing_add_test(objects
  SOURCES
    test_euclidean_clusters.cpp
    test_object_features.cpp
    test_random_forest.cpp
  LIBS footing::perception_objects footing_dep::boost footing_test_alloc_counter)
# The synthetic sweep of the obstacle tests (synthetic_sweep.hpp).
target_include_directories(test_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../perception_obstacles)
# The trainer (sklearn) and footing-object-forest run for real: the C++ forest's
# probabilities against sklearn's predict_proba on a seeded synthetic table, bad CSV rows
# and a corrupted model refused naming the file.
if(TARGET footing-object-forest AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME object_forest_cli
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/object_forest_cli_test.py
            ${PROJECT_SOURCE_DIR}/perception/objects/tools/footing_train_objects.py $<TARGET_FILE:footing-object-forest>)
  set_tests_properties(object_forest_cli PROPERTIES LABELS "unit;tools")
endif()
