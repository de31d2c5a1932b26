# flock-leader: the vehicle node (agent/) with the leader's path guidance, role LEADER.
add_executable(flock-leader src/main.cpp)
target_link_libraries(flock-leader PRIVATE flock::vehicle_node)
