# DDS system benchmark: the raw round-trip probe (the system benchmark itself is
# tests/bench/system_bench.py, run by hand: `tests/bench/system_bench.py build/bin --out FILE`;
# it is not part of ctest).
add_executable(flock-dds-ping ${CMAKE_CURRENT_LIST_DIR}/dds/dds_ping.cpp)
# flock::idl_typeobject: the SQL content filter needs the TypeObjects registered. Only this probe
# links them; the nodes do not, and no participant announces type information (docs/interop.md).
target_link_libraries(flock-dds-ping PRIVATE flock::dds flock::idl_typeobject CLI11::CLI11)
