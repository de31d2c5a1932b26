# One file per area: core.cmake (algorithm, sim models, config, runner), bridges.cmake
# (NatNet, Tello), dds.cmake (DDS layer and processes; only with FLOCK_DDS_ENABLED).
set(flock_test_areas core bridges)
if(FLOCK_DDS_ENABLED)
  list(APPEND flock_test_areas dds)
endif()
foreach(area IN LISTS flock_test_areas)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
  endif()
endforeach()
