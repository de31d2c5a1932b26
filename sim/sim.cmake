# flock-sim: the DDS node around the vehicle models (sim/node); --emulate-lab puts them behind the
# virtual lab (node/lab_node.cpp, flock::virtual_lab from sim/lab).
add_executable(flock-sim node/main.cpp node/sim_node.cpp node/lab_node.cpp)
target_link_libraries(flock-sim PRIVATE flock::dds flock::sim_models flock::config
                      flock::virtual_lab CLI11::CLI11)
