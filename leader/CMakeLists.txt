# flock-leader: the agent node with path guidance (agent/), role LEADER.
add_executable(flock-leader src/main.cpp)
target_link_libraries(flock-leader PRIVATE flock::agent_node)
