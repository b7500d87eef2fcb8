# Camera pixel formats (pure): YUYV/RGB24 -> RGB8, the MJPEG decoder around libturbojpeg,
# sequence-gap and timestamp arithmetic. Shared by the V4L2 camera, the simulated camera
# and the daemon's replay, so all three decode with the same code; unit-tested on the host
# (tests/hal_pixel_format).
footing_library(hal_pixel_format MODULE hal ALLOWED core EXTERNAL footing_dep::turbojpeg
  SOURCES src/pixel_convert.cpp
  PUBLIC_LIBS footing::core
  PRIVATE_LIBS footing_dep::turbojpeg)
