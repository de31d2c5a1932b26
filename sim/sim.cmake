# flock-sim: the DDS node around the vehicle models (sim/node).
add_executable(flock-sim node/main.cpp node/sim_node.cpp)
target_link_libraries(flock-sim PRIVATE flock::dds flock::sim_models flock::config flock::experiment)
