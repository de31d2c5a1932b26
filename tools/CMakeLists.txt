# Operator and research tools: flock-experiment (no DDS), flock-ctl and flock-swarm (DDS).
add_subdirectory(experiment)
if(FLOCK_DDS_ENABLED)
  foreach(tool ctl swarm)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
      add_subdirectory(${tool})
    endif()
  endforeach()
endif()
