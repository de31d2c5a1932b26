# flock::tello — Tello SDK state parser, world-velocity -> rc mapping and the clock-free
# TelloLink state machine. C++ standard library only: no sockets, so the fuzz build can link it.
add_library(flock_tello STATIC
  src/state.cpp
  src/rc_mapping.cpp
  src/tello_link.cpp
)
add_library(flock::tello ALIAS flock_tello)
target_include_directories(flock_tello PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flock_tello PUBLIC cxx_std_23)
set_target_properties(flock_tello PROPERTIES POSITION_INDEPENDENT_CODE ON)
