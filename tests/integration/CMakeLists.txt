# One file per area: core.cmake (algorithm, sim models, config, runner), bridges.cmake
# (NatNet, Tello), dds.cmake (DDS layer and processes; only with FLOCK_DDS_ENABLED), lab.cmake
# (the virtual lab: flock-sim --emulate-lab with both bridges in the loop; DDS builds only),
# security.cmake (DDS-Security: keystore, enclaves, intruders; DDS builds only),
# install.cmake (cmake --install and a run with the source tree hidden; DDS builds only),
# view.cmake (flock-view in a browser and for Foxglove clients; DDS builds only).
set(flock_test_areas core bridges)
if(FLOCK_DDS_ENABLED)
  list(APPEND flock_test_areas dds security lab install view)
endif()
foreach(area IN LISTS flock_test_areas)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
  endif()
endforeach()
