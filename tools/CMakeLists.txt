# Operator and research tools: flock-experiment (no DDS), flock-ctl, flock-swarm and flock-view (DDS).
add_subdirectory(experiment)
if(FLOCK_DDS_ENABLED)
  foreach(tool ctl swarm view)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
      add_subdirectory(${tool})
    endif()
  endforeach()
endif()
