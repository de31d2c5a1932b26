# flock-ctl: the operator tool (missions, jog, echo, status, bad-sample injection).
add_executable(flock-ctl src/main.cpp src/ctl.cpp)
target_link_libraries(flock-ctl PRIVATE flock::dds flock::config CLI11::CLI11)
