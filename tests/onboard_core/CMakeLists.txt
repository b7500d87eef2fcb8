# The on-board terrain pipeline (platform/onboard_core) on its own: a simulated clock, a
# synthetic scene and a recording FrameSink, no devices and no composition root.
footing_add_test(onboard_core SOURCES test_onboard_core.cpp LIBS footing::onboard_core LABELS pipeline)
