# The on-board terrain pipeline (platform/pipeline) on its own: a simulated clock, a
# synthetic scene and a recording FrameSink, no devices and no composition root.
footing_add_test(terrain_pipeline SOURCES test_terrain_pipeline.cpp LIBS footing::terrain_pipeline LABELS pipeline)
