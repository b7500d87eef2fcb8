footing_add_test(geometry SOURCES test_camera_model.cpp test_tilted_laser.cpp test_projection.cpp
  test_camera_info_yaml.cpp
  LIBS footing::perception_geometry footing::platform)

# Issue 18: footing-camera-info accepted fx = 1e308 and k1 = 1e300; now exit 1 naming
# the file, the line, the column and the field.
if(TARGET footing-camera-info)
  set(cam_head "image_width: 640\\nimage_height: 480\\ncamera_matrix:\\n  rows: 3\\n  cols: 3\\n")
  foreach(case "fx;  data: [1e308, 0, 319.5, 0, 525, 239.5, 0, 0, 1]\\n;:6:10: camera_matrix.data[0]: fx 1e+308 is out of range"
               "k1;  data: [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1]\\ndistortion_coefficients:\\n  data: [1e300, 0, 0, 0, 0]\\n;:8:10: distortion_coefficients.data[0]: k1 1e+300 is out of range")
    list(GET case 0 name)
    list(GET case 1 body)
    list(GET case 2 expect)
    add_test(NAME geometry_camera_info_tool_${name}
      COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:footing-camera-info> "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
              -DINPUT_FILE=${CMAKE_CURRENT_BINARY_DIR}/bad-${name}.yaml "-DINPUT_TEXT=${cam_head}${body}"
              -DARGS=@FILE@ "-DEXPECT=@FILE@${expect}"
              -P ${CMAKE_SOURCE_DIR}/tests/support/expect_tool_error.cmake)
    set_tests_properties(geometry_camera_info_tool_${name} PROPERTIES LABELS "unit;input")
  endforeach()
endif()
