# V4L2 backend of hal::Camera. pixel_convert.cpp is pure (YUYV/RGB24 -> RGB8, the MJPEG
# decoder around libturbojpeg, sequence-gap and timestamp arithmetic) and unit-tested on
# the host (tests/camera); v4l2_camera.cpp holds the ioctls and is tested against vivid
# in a VM (tests/kernel).
footing_library(hal_v4l2 MODULE hal ALLOWED core EXTERNAL footing_dep::turbojpeg
  SOURCES src/pixel_convert.cpp src/v4l2_camera.cpp
  PUBLIC_LIBS footing::hal_interfaces
  PRIVATE_LIBS footing_dep::turbojpeg)
