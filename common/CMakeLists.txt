# flock_config: config files, presets and flags shared by every process (no DDS; fuzzable).
# flock_udp (udp/): the UDP sockets of the bridges and the virtual lab.
# flock_app (below): run shell, status file, logging, clocks, CLI parser (not in the fuzz build).
# flock_dds (dds.cmake): participant factory, typed topics, validation.
include(${CMAKE_CURRENT_SOURCE_DIR}/config.cmake)
# flock::udp — POSIX IPv4 UDP sockets shared by both bridges and the virtual lab (not in the fuzz build).
if(NOT FLOCK_BUILD_FUZZ)
  add_library(flock_udp STATIC udp/src/udp_socket.cpp)
  add_library(flock::udp ALIAS flock_udp)
  target_include_directories(flock_udp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/udp/include)
  target_compile_features(flock_udp PUBLIC cxx_std_23)

  # flock::app — what every process has around its work: the run/stop shell (signals, systemd
  # notify), status file, logging, clocks and the command-line parser (no DDS).
  add_library(flock_app STATIC src/app/run_shell.cpp src/app/status_file.cpp src/app/logging.cpp src/app/cli.cpp)
  add_library(flock::app ALIAS flock_app)
  target_include_directories(flock_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(flock_app PUBLIC spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE flock::parse)
endif()
if(FLOCK_DDS_ENABLED AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
endif()
