# Bridges area: both bridge executables on loopback DDS with a fake Motive and a fake Tello.
# Included from tests/integration/CMakeLists.txt (DDS builds only).
if(TARGET flock-mocap-bridge AND TARGET flock-tello-bridge)
  set(FLOCK_NATNET_TESTDATA_DIR "${PROJECT_SOURCE_DIR}/tests/data/natnet")
  add_executable(flock_test_bridges_dds ${CMAKE_CURRENT_LIST_DIR}/bridges/bridges_dds_test.cpp)
  target_link_libraries(flock_test_bridges_dds PRIVATE flock::dds flock::udp flock::natnet GTest::gtest_main)
  target_compile_definitions(flock_test_bridges_dds PRIVATE
    FLOCK_NATNET_TESTDATA_DIR="${FLOCK_NATNET_TESTDATA_DIR}"
    FLOCK_MOCAP_BRIDGE_EXE="$<TARGET_FILE:flock-mocap-bridge>"
    FLOCK_TELLO_BRIDGE_EXE="$<TARGET_FILE:flock-tello-bridge>")
  add_dependencies(flock_test_bridges_dds flock-mocap-bridge flock-tello-bridge)
  gtest_discover_tests(flock_test_bridges_dds PROPERTIES LABELS integration TIMEOUT 60 DISCOVERY_TIMEOUT 30)
endif()
