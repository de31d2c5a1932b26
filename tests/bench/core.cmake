add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE flock::core flock::experiment benchmark::benchmark)
