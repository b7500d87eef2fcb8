# The on-board terrain pipeline (platform/onboard_core) on its own: a simulated clock, a
# synthetic scene and a recording FrameSink, no devices and no composition root.
footing_add_test(terrain_pipeline SOURCES test_terrain_pipeline.cpp LIBS footing::onboard_core LABELS pipeline)
