# flock_config: config files, presets and flags shared by every process (no DDS; fuzzable).
# flock_udp (udp/): the UDP sockets of the bridges and the virtual lab.
# flock_dds (dds.cmake): participant factory, typed topics, logging, run/stop shell, mode machine.
include(${CMAKE_CURRENT_SOURCE_DIR}/config.cmake)
# flock::udp — POSIX IPv4 UDP sockets shared by both bridges and the virtual lab (not in the fuzz build).
if(NOT FLOCK_BUILD_FUZZ)
  add_library(flock_udp STATIC udp/src/udp_socket.cpp)
  add_library(flock::udp ALIAS flock_udp)
  target_include_directories(flock_udp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/udp/include)
  target_compile_features(flock_udp PUBLIC cxx_std_23)
endif()
if(FLOCK_DDS_ENABLED AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
endif()
