# flock_config: config files, presets and flags shared by every process (no DDS; fuzzable).
# flock_dds (dds.cmake): participant factory, typed topics, logging, run/stop shell, mode machine.
include(${CMAKE_CURRENT_SOURCE_DIR}/config.cmake)
if(FLOCK_DDS_ENABLED AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
endif()
