# flock::modes — the agent's failsafe mode machine (pure: no DDS, no clock).
add_library(flock_modes STATIC src/dds/mode_machine.cpp)
add_library(flock::modes ALIAS flock_modes)
target_include_directories(flock_modes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_modes PUBLIC flock::config)

# flock::dds — participant factory from XML profiles, typed topics, validation, logging, run shell.
add_library(flock_dds STATIC
  src/dds/participant.cpp
  src/dds/logging.cpp
  src/dds/run_shell.cpp
  src/dds/validation.cpp
  src/dds/convert.cpp
  src/dds/cli.cpp
  src/dds/status_file.cpp
  src/dds/mission_gate.cpp
  src/dds/names.cpp
  src/dds/security.cpp
)
add_library(flock::dds ALIAS flock_dds)
target_include_directories(flock_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_dds
  PUBLIC flock::idl flock::modes flock::core fastrtps spdlog::spdlog CLI11::CLI11 PRIVATE flock::data_dir
  nlohmann_json::nlohmann_json OpenSSL::Crypto)
