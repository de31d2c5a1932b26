# flock-swarm: supervisor of sim, leader and agents, plus the DDS monitor that writes the run folder.
add_library(flock_swarm STATIC src/monitor.cpp src/supervisor.cpp src/swarm_app.cpp)
add_library(flock::swarm ALIAS flock_swarm)
target_include_directories(flock_swarm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_swarm PUBLIC flock::dds flock::runlog flock::config)

add_executable(flock-swarm src/main.cpp)
target_link_libraries(flock-swarm PRIVATE flock::swarm CLI11::CLI11)
