add_executable(unit_core
  core/test_potentials.cpp
  core/test_mrf_controller.cpp
  core/test_mrf_isa.cpp
  core/test_controller_factory.cpp
  core/test_selection_metrics.cpp
  core/test_paths_models_config.cpp
  core/test_runner.cpp
  core/test_number_parse.cpp
  core/test_lost_vehicles.cpp
  core/test_separation_guard.cpp
  core/test_velocity_estimator.cpp
  core/test_jog.cpp
  core/test_guidance.cpp
  core/test_spatial_grid.cpp
  core/test_spatial_cells.cpp
  core/test_runner_scale.cpp
)
target_link_libraries(unit_core PRIVATE flock::core flock::sim_models flock::config flock::runlog
                      flock::experiment GTest::gtest_main)
gtest_discover_tests(unit_core PROPERTIES LABELS unit)

add_test(NAME experiment_cli_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/cli_errors.sh $<TARGET_FILE:flock-experiment>)
set_tests_properties(experiment_cli_errors PROPERTIES LABELS unit)
