add_executable(footing-sim-hokuyo footing_sim_hokuyo.cpp)
target_link_libraries(footing-sim-hokuyo PRIVATE footing::hal_sim footing::tool footing_warnings)
