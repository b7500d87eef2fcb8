# footing::daemon (platform/daemon): the composition root's loop, the CAN monitor, the
# footingd program itself and its install tree. The platform library's parts it is built
# on (queues, log, record, ...) are tested in tests/platform.

footing_add_test(device_factory SOURCES test_device_factory.cpp LIBS footing::device_factory LABELS daemon)

# The loop and the program run on sim.yaml: they need the simulator. A footingd built
# without it (FOOTING_WITH_SIM=OFF) must refuse sim.yaml, saying why.
set(daemon_sim_tests "")
if(FOOTING_WITH_SIM)
  footing_add_test(daemon_loop SOURCES test_daemon_loop.cpp
    LIBS footing::daemon footing::hal_sim footing_test_alloc_counter LABELS daemon)

  # The program itself, as a child process (under the emulator in cross builds).
  footing_add_test(footingd SOURCES test_footingd.cpp LIBS footing::platform LABELS daemon)
  add_dependencies(test_footingd footingd)
  target_compile_definitions(test_footingd PRIVATE
    FOOTINGD_PATH="$<TARGET_FILE:footingd>"
    FOOTINGD_EMULATOR="$<JOIN:${CMAKE_CROSSCOMPILING_EMULATOR},|>")
  # Bad recordings, model files and training sizes refused by the program (issue 18).
  footing_add_test(footingd_inputs SOURCES test_footingd_inputs.cpp
    LIBS footing::platform footing::perception_intensity LABELS daemon)
  add_dependencies(test_footingd_inputs footingd)
  target_compile_definitions(test_footingd_inputs PRIVATE
    FOOTINGD_PATH="$<TARGET_FILE:footingd>"
    FOOTINGD_EMULATOR="$<JOIN:${CMAKE_CROSSCOMPILING_EMULATOR},|>")
  # The loop with the live view and a viewer that never reads (issue 16).
  footing_add_test(daemon_live_view SOURCES test_live_view_loop.cpp
    LIBS footing::daemon footing_test_alloc_counter footing_test_ws_client LABELS "daemon;live_view")
  # The overlay made from the publisher's copy of a frame, never its reused slot.
  footing_add_test(daemon_live_view_frames SOURCES test_live_view_frames.cpp
    LIBS footing::daemon footing_test_alloc_counter footing_test_ws_client footing_dep::turbojpeg
      footing_dep::nlohmann_json LABELS "daemon;live_view")
  list(APPEND daemon_sim_tests footingd footingd_inputs daemon_live_view daemon_live_view_frames)
else()
  add_test(NAME footingd_refuses_sim
    COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:footingd>
            --config ${CMAKE_SOURCE_DIR}/platform/packaging/examples/sim.yaml)
  set_tests_properties(footingd_refuses_sim PROPERTIES LABELS "unit;daemon" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "built without it \\(FOOTING_WITH_SIM=OFF\\)")
endif()

# Packaging: the install tree (needs footingd built; runs no target code).
add_test(NAME footingd_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(footingd_install PROPERTIES LABELS "unit;daemon")

# qemu-user on the CI machine hangs multi-threaded test programs: the threaded cases skip
# themselves in cross builds (they run natively and under ASan).
footing_test_under_emulation(${daemon_sim_tests})

# The replay source on its own: the queues it fills, on simulated host time.
footing_add_test(daemon_replay_source SOURCES test_replay_source.cpp
  LIBS footing::daemon footing::hal_sim LABELS "daemon;replay")

# Issue 18's input surfaces at the daemon: stamps the CAN monitor gets from a replay.
footing_add_test(daemon_input SOURCES test_input_stamps.cpp
  LIBS footing::daemon footing::hal_sim LABELS "daemon;input")
