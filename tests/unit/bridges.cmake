# Bridges area (mocap_bridge, tello_bridge). Included from tests/unit/CMakeLists.txt.
# Real NatNet captures live in tests/data/natnet (BSD-3, see its LICENSE and PROVENANCE.md); the
# tests read them from FLOCK_NATNET_TESTDATA_DIR (configure time) or $FLOCK_TESTDATA_DIR (run time).
set(FLOCK_NATNET_TESTDATA_DIR "${PROJECT_SOURCE_DIR}/tests/data/natnet")
set(_bridges_dir ${CMAKE_CURRENT_LIST_DIR}/bridges)

add_executable(flock_test_natnet
  ${_bridges_dir}/natnet_real_packets_test.cpp
  ${_bridges_dir}/natnet_pcap_replay_test.cpp
  ${_bridges_dir}/natnet_roundtrip_test.cpp
  ${_bridges_dir}/natnet_malformed_test.cpp
  ${_bridges_dir}/natnet_frame_conversion_test.cpp
  ${_bridges_dir}/natnet_encoder_test.cpp
)
target_link_libraries(flock_test_natnet PRIVATE flock::natnet GTest::gtest_main)
target_compile_definitions(flock_test_natnet PRIVATE
  FLOCK_NATNET_TESTDATA_DIR="${FLOCK_NATNET_TESTDATA_DIR}")
gtest_discover_tests(flock_test_natnet PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

add_executable(flock_test_tello
  ${_bridges_dir}/tello_state_test.cpp
  ${_bridges_dir}/tello_rc_mapping_test.cpp
  ${_bridges_dir}/tello_link_test.cpp
  ${_bridges_dir}/tello_emulator_test.cpp
)
target_link_libraries(flock_test_tello PRIVATE flock::tello GTest::gtest_main)
gtest_discover_tests(flock_test_tello PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

# Loopback UDP tests (no DDS, 127.0.0.0/8 only): label `integration`.
add_executable(flock_test_bridges_loopback
  ${_bridges_dir}/natnet_client_loopback_test.cpp
  ${_bridges_dir}/natnet_server_loopback_test.cpp
  ${_bridges_dir}/tello_driver_loopback_test.cpp
  ${_bridges_dir}/hover_watchdog_loopback_test.cpp
  ${_bridges_dir}/virtual_lab_loopback_test.cpp
)
target_link_libraries(flock_test_bridges_loopback PRIVATE
  flock::natnet_client flock::natnet_server flock::tello_udp flock::virtual_lab GTest::gtest_main)
target_compile_definitions(flock_test_bridges_loopback PRIVATE
  FLOCK_NATNET_TESTDATA_DIR="${FLOCK_NATNET_TESTDATA_DIR}")
gtest_discover_tests(flock_test_bridges_loopback PROPERTIES LABELS integration DISCOVERY_TIMEOUT 30)

# The mocap bridge's pose tracking (frame advance, frozen bodies, jump gate, velocity): pure.
add_executable(flock_test_mocap_tracking ${_bridges_dir}/pose_tracker_test.cpp)
target_link_libraries(flock_test_mocap_tracking PRIVATE flock::mocap_tracking GTest::gtest_main)
gtest_discover_tests(flock_test_mocap_tracking PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
