# sim/: the simulated world (scene, ray casting, laser model, renderer, collection) and
# the device adapters that feed the simulated HAL backends (hal/sim*) from it. Used by
# the HIL bench (bench/) and, through one device factory, by footingd's sim backends.
# May link core, perception and hal; never platform (docs/architecture.md).
add_subdirectory(world)
add_subdirectory(devices)
