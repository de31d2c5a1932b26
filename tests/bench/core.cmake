add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE flock::core flock::experiment benchmark::benchmark)

# Fixed work for instruction counts: valgrind --tool=callgrind build/bin/mrf_step_count 2 101
add_executable(mrf_step_count mrf_step_count.cpp)
target_link_libraries(mrf_step_count PRIVATE flock::core)

# The batch runner's real-time factor at 7 … 10 000 vehicles, 1 and 2 threads (JSON; not a test).
add_executable(bench_runner_scale bench_runner_scale.cpp)
target_link_libraries(bench_runner_scale PRIVATE flock::experiment flock::config CLI11::CLI11)
