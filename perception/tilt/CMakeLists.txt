# footing::perception_tilt: the tilt unit's angle as a function of time (the nod profile
# and the model fitted to the index switch's events). Pure: no clock, no I/O. The sysfs
# PWM driver (hal/tilt) and the terrain pipeline both use it.
footing_library(perception_tilt MODULE perception ALLOWED core
  SOURCES src/tilt_model.cpp
  PUBLIC_LIBS footing::core)
