# DDS system benchmark: the raw round-trip probe (the system benchmark itself is
# tests/bench/system_bench.py, run by hand: `tests/bench/system_bench.py build/bin --out FILE`;
# it is not part of ctest).
add_executable(flock-dds-ping ${CMAKE_CURRENT_LIST_DIR}/dds/dds_ping.cpp)
target_link_libraries(flock-dds-ping PRIVATE flock::dds CLI11::CLI11)
