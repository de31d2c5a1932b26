# flock::sim_models — vehicle models shared by flock-sim and flock-experiment (no DDS).
add_library(flock_sim_models STATIC src/vehicle_model.cpp)
add_library(flock::sim_models ALIAS flock_sim_models)
target_include_directories(flock_sim_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_sim_models PUBLIC flock::core)
set_target_properties(flock_sim_models PROPERTIES POSITION_INDEPENDENT_CODE ON)

# flock::virtual_lab — emulated Motive + emulated Tellos for `flock-sim --emulate-lab` (lab/): the
# sim's stand-in for the lab hardware, built on the bridges' protocol libraries (NatNet server,
# Tello emulator endpoint), never on the bridge applications.
if(NOT FLOCK_BUILD_FUZZ)
  add_library(flock_virtual_lab STATIC lab/src/virtual_lab.cpp)
  add_library(flock::virtual_lab ALIAS flock_virtual_lab)
  target_include_directories(flock_virtual_lab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lab/include)
  target_link_libraries(flock_virtual_lab PUBLIC flock::natnet_server flock::tello_udp)
endif()

# flock-sim (DDS node) is defined in sim.cmake by the DDS area.
if(FLOCK_DDS_ENABLED AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake)
endif()
