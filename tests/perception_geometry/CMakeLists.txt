footing_add_test(geometry SOURCES test_camera_model.cpp test_tilted_laser.cpp test_projection.cpp
  LIBS footing::perception_geometry)
