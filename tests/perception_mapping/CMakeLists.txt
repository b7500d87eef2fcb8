footing_add_test(mapping SOURCES test_terrain_grid.cpp LIBS footing::perception_mapping)
