# flock::dds — participant factory from XML profiles, typed topics, names, sample validation and
# conversion, the mission gate, the DDS processes' shared flags.
add_library(flock_dds STATIC
  src/dds/participant.cpp
  src/dds/validation.cpp
  src/dds/convert.cpp
  src/dds/cli.cpp
  src/dds/mission_gate.cpp
  src/dds/names.cpp
  src/dds/security.cpp
  src/dds/spatial.cpp
  src/dds/peer_health.cpp
)
add_library(flock::dds ALIAS flock_dds)
target_include_directories(flock_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_dds
  PUBLIC flock::idl flock::app flock::failsafe flock::core fastrtps spdlog::spdlog CLI11::CLI11
  PRIVATE flock::data_dir OpenSSL::Crypto)
