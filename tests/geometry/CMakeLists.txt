footing_add_test(geometry SOURCES test_camera_model.cpp test_tilted_laser.cpp test_projection.cpp
  test_camera_info_yaml.cpp
  LIBS footing::perception_geometry footing::platform)
