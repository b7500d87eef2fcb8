# The tilt unit's Linux backend: PWM sysfs + an index switch on any
# footing::hal::GpioInput. The servo's angle model it keeps is pure and lives in
# perception/tilt.
footing_library(hal_tilt MODULE hal ALLOWED core perception
  SOURCES
    src/sysfs_tilt_unit.cpp
  PUBLIC_LIBS footing::hal_interfaces footing::perception_tilt)
