# flock::tello — Tello SDK state parser, world-velocity -> rc mapping and the clock-free
# TelloLink state machine. C++ standard library only: no sockets, so the fuzz build can link it.
add_library(flock_tello STATIC
  src/state.cpp
  src/rc_mapping.cpp
  src/tello_link.cpp
  src/drone_map.cpp
  src/tello_emulator.cpp
)
add_library(flock::tello ALIAS flock_tello)
target_include_directories(flock_tello PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flock_tello PUBLIC cxx_std_23)
target_link_libraries(flock_tello PRIVATE flock::parse)
set_target_properties(flock_tello PROPERTIES POSITION_INDEPENDENT_CODE ON)

# flock::tello_udp — the UDP driver for one or several Tellos, and the emulated Tello endpoint of
# the virtual lab (not in the fuzz build).
if(NOT FLOCK_BUILD_FUZZ)
  add_library(flock_tello_udp STATIC src/tello_driver.cpp src/tello_emulator_endpoint.cpp src/hover_watchdog.cpp)
  add_library(flock::tello_udp ALIAS flock_tello_udp)
  target_link_libraries(flock_tello_udp PUBLIC flock::tello flock::udp)
endif()

# flock-tello-bridge: the DDS node (needs the DDS layer of common/).
if(FLOCK_DDS_ENABLED AND TARGET flock_dds)
  add_executable(flock-tello-bridge app/main.cpp app/tello_bridge_node.cpp)
  target_link_libraries(flock-tello-bridge PRIVATE flock::tello_udp flock::dds flock::config)
endif()
