# footing::platform: image and candump files, configuration and the guarded YAML reader,
# camera_info, read_file(), queues, logging, sd_notify, signals, realtime, health,
# record/replay and the recorder thread.
footing_add_test(platform
  SOURCES test_image_io.cpp test_image_limits.cpp test_candump_log.cpp test_camera_info_yaml.cpp test_read_file.cpp
  LIBS footing::platform)
footing_add_test(config SOURCES test_config.cpp test_yaml_strict.cpp LIBS footing::platform footing_dep::yaml_cpp
  LABELS "daemon;input")

footing_add_test(daemon_queue SOURCES test_queue.cpp
  LIBS footing::platform footing_dep::boost footing_test_alloc_counter Threads::Threads LABELS daemon)
footing_add_test(daemon_log SOURCES test_log.cpp
  LIBS footing::platform footing_test_alloc_counter LABELS daemon)
footing_add_test(daemon_runtime SOURCES test_runtime.cpp
  LIBS footing::platform footing_test_alloc_counter Threads::Threads LABELS daemon)
footing_add_test(daemon_record SOURCES test_record.cpp test_record_faults.cpp
  LIBS footing::platform footing_test_alloc_counter LABELS daemon)
footing_add_test(daemon_health SOURCES test_health.cpp LIBS footing::platform LABELS daemon)
footing_add_test(worker_pool SOURCES test_worker_pool.cpp
  LIBS footing::platform footing_test_alloc_counter Threads::Threads LABELS daemon)
footing_add_test(daemon_recorder SOURCES test_record_queue.cpp
  LIBS footing::platform footing_test_alloc_counter Threads::Threads LABELS daemon)

# qemu-user on the CI machine hangs multi-threaded test programs: the threaded cases skip
# themselves in cross builds (they run natively and under ASan).
footing_test_under_emulation(daemon_queue daemon_runtime daemon_recorder worker_pool)

# Issue 18: footing-camera-info accepted fx = 1e308 and k1 = 1e300; now exit 1 naming
# the file, the line, the column and the field (the tool reads through platform's camera_info reader).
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
