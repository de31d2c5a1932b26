# flock::agent_node — the DDS node around one vehicle's guidance (followers and the leader).
add_library(flock_agent_node STATIC src/agent_node.cpp)
add_library(flock::agent_node ALIAS flock_agent_node)
target_include_directories(flock_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_agent_node PUBLIC flock::dds flock::config flock::core)

add_executable(flock-agent src/main.cpp)
target_link_libraries(flock-agent PRIVATE flock::agent_node)
