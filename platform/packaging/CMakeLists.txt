# Install rules and the Debian package (CPack DEB) for footingd. Included from
# platform/daemon/CMakeLists.txt. Everything installs below the prefix (GNUInstallDirs),
# so `cmake --install build/x --prefix /tmp/x` is safe; the package uses prefix /usr:
#
#   /usr/bin/footingd
#   /usr/lib/systemd/system/footingd.service
#   /usr/lib/udev/rules.d/60-footing-hokuyo.rules
#   /usr/lib/sysusers.d/footing.conf
#   /usr/share/footing/footing.dbc                (once locomotion_if ships it)
#   /usr/share/footing/examples/{sim,robot}.yaml, camera_info_640x480.yaml
#   /usr/share/doc/footing/{configuration,daemon}.md
include(GNUInstallDirs)

set(FOOTING_PACKAGE_PREFIX /usr CACHE STRING "Install prefix inside the Debian package")
set(FOOTING_UNIT_BINDIR ${FOOTING_PACKAGE_PREFIX}/${CMAKE_INSTALL_BINDIR})
configure_file(${CMAKE_CURRENT_LIST_DIR}/footingd.service.in ${CMAKE_CURRENT_BINARY_DIR}/footingd.service @ONLY)

install(TARGETS footingd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT footingd)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/footingd.service
        DESTINATION lib/systemd/system COMPONENT footingd)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/60-footing-hokuyo.rules DESTINATION lib/udev/rules.d COMPONENT footingd)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/footing.sysusers DESTINATION lib/sysusers.d RENAME footing.conf
        COMPONENT footingd)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/examples/sim.yaml ${CMAKE_CURRENT_LIST_DIR}/examples/robot.yaml
              ${CMAKE_CURRENT_LIST_DIR}/examples/camera_info_640x480.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/footing/examples COMPONENT footingd)
set(footing_dbc ${PROJECT_SOURCE_DIR}/locomotion_if/footing.dbc)
if(EXISTS ${footing_dbc})
  install(FILES ${footing_dbc} DESTINATION ${CMAKE_INSTALL_DATADIR}/footing COMPONENT footingd)
else()
  # Configure again once locomotion_if/footing.dbc exists; install() picks it up then.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/locomotion_if)
endif()
foreach(doc configuration.md daemon.md)
  if(EXISTS ${PROJECT_SOURCE_DIR}/docs/${doc})
    install(FILES ${PROJECT_SOURCE_DIR}/docs/${doc} DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT footingd)
  endif()
endforeach()

# Debian package. The architecture is the target's, so the aarch64 preset builds arm64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(footing_deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(armv7.*|arm|armhf)$")
  set(footing_deb_arch armhf)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(footing_deb_arch amd64)
else()
  set(footing_deb_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME footing)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Footing: terrain classification daemon for a small legged robot")
set(CPACK_PACKAGE_DESCRIPTION "footingd reads a tilting Hokuyo laser and a USB camera, classifies the ground ahead as grass, sand, concrete or metal and publishes terrain labels and a heartbeat on CAN. Runs as the unprivileged user footing under systemd.")
set(CPACK_PACKAGING_INSTALL_PREFIX ${FOOTING_PACKAGE_PREFIX})
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${footing_deb_arch})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "Footing maintainers <footing@localhost>")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
if(CMAKE_CROSSCOMPILING)
  # dpkg-shlibdeps cannot inspect a foreign-architecture binary without its -dev tree;
  # these are the runtime libraries footingd links (keep in step with docs/dependencies.md).
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.34), libgcc-s1, libstdc++6 (>= 12), libyaml-cpp0.7")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()
include(CPack)
