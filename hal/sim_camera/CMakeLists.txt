# Simulated camera: renders frames through a callback, encodes them as a V4L2 camera
# would deliver them (YUYV or MJPEG bytes), and decodes them with the same conversion
# code as the V4L2 backend (hal/pixel_format), so the bench exercises the real decode
# path and its error counters.
footing_library(hal_sim_camera MODULE hal ALLOWED core EXTERNAL footing_dep::turbojpeg
  SOURCES src/sim_camera.cpp src/frame_encoder.cpp
  PUBLIC_LIBS footing::hal_interfaces footing::hal_pixel_format
  PRIVATE_LIBS footing_dep::turbojpeg)
