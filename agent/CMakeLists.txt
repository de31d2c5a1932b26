# flock::vehicle_node — the DDS node around one vehicle's guidance and its command line, shared by
# flock-agent (a follower) and flock-leader (leader/).
add_library(flock_vehicle_node STATIC src/vehicle_node.cpp src/vehicle_main.cpp)
add_library(flock::vehicle_node ALIAS flock_vehicle_node)
target_include_directories(flock_vehicle_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_vehicle_node PUBLIC flock::dds flock::config flock::core)

add_executable(flock-agent src/main.cpp)
target_link_libraries(flock-agent PRIVATE flock::vehicle_node)
