# ctest footingd_install: `cmake --install` into a scratch prefix puts every file where
# docs/daemon.md says, and the unit and udev rule say what they must.
#   cmake -DBUILD_DIR=... -DPREFIX=... -P check_install.cmake
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --component footingd
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
foreach(f bin/footingd lib/systemd/system/footingd.service lib/udev/rules.d/60-footing-hokuyo.rules
          lib/sysusers.d/footing.conf share/footing/examples/sim.yaml share/footing/examples/robot.yaml
          share/footing/examples/camera_info_640x480.yaml)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(READ ${PREFIX}/lib/systemd/system/footingd.service unit)
foreach(line "Type=notify" "User=footing" "WatchdogSec=" "AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK"
             "ExecStart=/usr/bin/footingd --config /etc/footing/footingd.yaml" "KillSignal=SIGTERM")
  string(FIND "${unit}" "${line}" at)
  if(at LESS 0)
    message(FATAL_ERROR "footingd.service lacks: ${line}")
  endif()
endforeach()
file(READ ${PREFIX}/lib/udev/rules.d/60-footing-hokuyo.rules rules)
foreach(line [[ATTRS{idVendor}=="15d1"]] [[ATTRS{idProduct}=="0000"]] [[SYMLINK+="hokuyo"]] [[GROUP="footing"]])
  string(FIND "${rules}" "${line}" at)
  if(at LESS 0)
    message(FATAL_ERROR "udev rule lacks: ${line}")
  endif()
endforeach()
file(READ ${PREFIX}/lib/sysusers.d/footing.conf users)
if(NOT users MATCHES "\nu footing ")
  message(FATAL_ERROR "sysusers.d file does not create user footing")
endif()
# systemd's own check of the unit (where systemd-analyze exists), with ExecStart pointed
# at the installed binary (verify insists that it exists).
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  string(REPLACE "/usr/bin/footingd" "${PREFIX}/bin/footingd" local_unit "${unit}")
  file(WRITE ${PREFIX}/verify/footingd.service "${local_unit}")
  execute_process(COMMAND ${SYSTEMD_ANALYZE} verify ${PREFIX}/verify/footingd.service
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT "${out}" STREQUAL "")
    message(FATAL_ERROR "systemd-analyze verify footingd.service: ${rc}\n${out}")
  endif()
endif()
file(REMOVE_RECURSE ${PREFIX})
message(STATUS "install tree OK")
