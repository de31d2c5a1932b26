add_library(flock_experiment STATIC src/experiment.cpp src/report.cpp src/commands.cpp src/tune.cpp)
add_library(flock::experiment ALIAS flock_experiment)
target_include_directories(flock_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_experiment PUBLIC flock::core flock::sim_models flock::config flock::runlog)

add_executable(flock-experiment main.cpp)
target_link_libraries(flock-experiment PRIVATE flock::experiment CLI11::CLI11)
