# footing::onboard_core, the on-board core: the streaming pipeline without threads or devices:
# scans, images and tilt index events in; labels, the terrain map and protected CAN
# frames out. footingd and the HIL bench both run it, so the bench judges the same code
# the robot runs.
# (perception/pipeline is Algorithm 1 itself, which this core drives.)
footing_library(onboard_core MODULE platform
  ALLOWED core perception hal locomotion_if platform
  SOURCES src/terrain_pipeline.cpp
  PUBLIC_LIBS footing::platform footing::perception footing::hal_interfaces
              footing::locomotion_if)
