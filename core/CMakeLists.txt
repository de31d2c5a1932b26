# flock::core — the algorithm. Eigen only: no DDS, no sockets, no logging.
add_library(flock_core STATIC
  src/potentials.cpp
  src/candidates.cpp
  src/mrf_params.cpp
  src/mrf_controller.cpp
  src/controller_factory.cpp
  src/vasarhelyi.cpp
  src/olfati_saber.cpp
  src/neighbours.cpp
  src/metrics.cpp
  src/leader_path.cpp
  src/lost_vehicles.cpp
  src/separation_guard.cpp
  src/velocity_estimator.cpp
  src/jog.cpp
  src/guidance.cpp
  src/spatial_grid.cpp
  src/vehicle_params.cpp
)
add_library(flock::core ALIAS flock_core)
target_include_directories(flock_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_core PUBLIC Eigen3::Eigen)
set_target_properties(flock_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
