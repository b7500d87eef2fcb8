# V4L2 backend of hal::Camera. v4l2_camera.cpp holds the ioctls and is tested against
# vivid in a VM (tests/kernel); the pixel conversion it uses is hal/pixel_format.
footing_library(hal_v4l2 MODULE hal ALLOWED core
  SOURCES src/v4l2_camera.cpp
  PUBLIC_LIBS footing::hal_interfaces footing::hal_pixel_format)
