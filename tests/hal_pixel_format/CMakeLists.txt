# Host unit tests of the V4L2 backend's pure parts (conversions, MJPEG decoding, sequence
# gaps). The ioctl code is tested against vivid in a VM (tests/kernel).
footing_add_test(camera SOURCES test_pixel_convert.cpp LIBS footing::hal_pixel_format footing_dep::turbojpeg LABELS camera)
