add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE flock::core flock::experiment benchmark::benchmark)

# Fixed work for instruction counts: valgrind --tool=callgrind build/bin/mrf_step_count 2 101
add_executable(mrf_step_count mrf_step_count.cpp)
target_link_libraries(mrf_step_count PRIVATE flock::core)
