# One file per area: core.cmake (algorithm, sim models, config, runner), bridges.cmake
# (NatNet, Tello), dds.cmake (DDS layer and processes).
foreach(area core bridges dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
  endif()
endforeach()
