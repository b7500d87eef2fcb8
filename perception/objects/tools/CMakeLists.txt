# Object forest tools (hosted builds only): footing-object-forest scores a forest file on a
# features CSV. The trainer is footing_train_objects.py beside it (sklearn; run by
# /usr/bin/python3, not built).
add_executable(footing-object-forest footing_object_forest.cpp)
target_link_libraries(footing-object-forest PRIVATE footing::perception_objects footing::platform_io footing::tool
  footing_warnings)
