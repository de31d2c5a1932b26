# flock::natnet — NatNet parser, ENU conversion, body map, command encoding.
# C++ standard library only: no sockets, no logging, so the fuzz build can link it.
add_library(flock_natnet STATIC
  src/parser.cpp
  src/frame_conversion.cpp
  src/body_map.cpp
  src/commands.cpp
  src/version.cpp
  src/encoder.cpp
)
add_library(flock::natnet ALIAS flock_natnet)
target_include_directories(flock_natnet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flock_natnet PUBLIC cxx_std_23)
target_link_libraries(flock_natnet PRIVATE flock::parse)
set_target_properties(flock_natnet PROPERTIES POSITION_INDEPENDENT_CODE ON)

# flock::natnet_client — the NatNet client over UDP (CONNECT, KEEPALIVE, multicast join).
if(NOT FLOCK_BUILD_FUZZ)
  add_library(flock_natnet_client STATIC src/natnet_client.cpp)
  add_library(flock::natnet_client ALIAS flock_natnet_client)
  target_link_libraries(flock_natnet_client PUBLIC flock::natnet flock::udp)

  # flock::natnet_server — emulates Motive (answers CONNECT, streams frames) for the virtual lab.
  add_library(flock_natnet_server STATIC src/natnet_server.cpp)
  add_library(flock::natnet_server ALIAS flock_natnet_server)
  target_link_libraries(flock_natnet_server PUBLIC flock::natnet flock::udp)

  # flock::mocap_tracking — frame advance, frozen bodies, jump gate, per-body velocity (pure).
  add_library(flock_mocap_tracking STATIC src/pose_tracker.cpp)
  add_library(flock::mocap_tracking ALIAS flock_mocap_tracking)
  target_include_directories(flock_mocap_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(flock_mocap_tracking PUBLIC flock::core)
endif()

# flock-mocap-bridge: the DDS node (needs the DDS layer of common/).
if(FLOCK_DDS_ENABLED AND TARGET flock_dds)
  add_executable(flock-mocap-bridge app/main.cpp app/mocap_bridge_node.cpp)
  target_link_libraries(flock-mocap-bridge PRIVATE flock::natnet_client flock::mocap_tracking flock::dds)
endif()
