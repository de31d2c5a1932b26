# Unit tests of the DDS layer's pure parts (no network): mode machine, sample validation, names.
add_executable(flock_dds_unit_tests
  ${CMAKE_CURRENT_LIST_DIR}/dds/mode_machine_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dds/validation_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dds/mission_gate_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dds/names_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dds/latency_histogram_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dds/peer_health_test.cpp)
target_link_libraries(flock_dds_unit_tests PRIVATE flock::dds GTest::gtest_main)
gtest_discover_tests(flock_dds_unit_tests PROPERTIES LABELS "unit;dds")

add_test(NAME dds_cli_number_errors
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/dds/cli_number_errors.sh $<TARGET_FILE_DIR:flock-swarm>)
set_tests_properties(dds_cli_number_errors PROPERTIES LABELS "unit;dds" TIMEOUT 300)
target_sources(flock_dds_unit_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dds/run_shell_test.cpp)

# flock-swarm's process supervisor (posix_spawn, signal mask, parent pid): local processes only.
if(TARGET flock_swarm)
  add_executable(flock_swarm_unit_tests ${CMAKE_CURRENT_LIST_DIR}/dds/supervisor_test.cpp)
  target_link_libraries(flock_swarm_unit_tests PRIVATE flock::swarm GTest::gtest_main)
  gtest_discover_tests(flock_swarm_unit_tests PROPERTIES LABELS "unit;dds")
endif()

# flock-view's frames (tools/view): JSON for the page and for Foxglove.
if(TARGET flock_view)
  add_executable(flock_view_unit_tests ${CMAKE_CURRENT_LIST_DIR}/view/frames_test.cpp)
  target_link_libraries(flock_view_unit_tests PRIVATE flock::view GTest::gtest_main)
  gtest_discover_tests(flock_view_unit_tests PROPERTIES LABELS "unit")
endif()
