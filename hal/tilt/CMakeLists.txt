# The tilt unit: the servo's angle model (pure) and its Linux backend (PWM sysfs + an
# index switch on any footing::hal::GpioInput).
footing_library(hal_tilt MODULE hal ALLOWED core
  SOURCES
    src/tilt_model.cpp
    src/sysfs_tilt_unit.cpp
  PUBLIC_LIBS footing::hal_interfaces)
