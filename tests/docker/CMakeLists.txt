# The compose swarm in real containers (docs/docker.md). Label docker; exit 77 = skipped where no
# Docker engine (or no Compose tool) is reachable. docker_image builds the base (debootstrap, once
# per machine) and the image; the other cases reuse both.
foreach(case image multicast swarm split)
  add_test(NAME docker_${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker.sh ${case} ${CMAKE_CURRENT_BINARY_DIR}/docker_${case})
  set_tests_properties(docker_${case} PROPERTIES LABELS docker RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(docker_multicast docker_swarm docker_split PROPERTIES DEPENDS docker_image)
# docker/compose.yaml is what the generator writes for 7 vehicles (no engine needed).
add_test(NAME docker_compose_generated
  COMMAND bash -c "bash '${PROJECT_SOURCE_DIR}/docker/compose.sh' 7 - | diff - '${PROJECT_SOURCE_DIR}/docker/compose.yaml'")
set_tests_properties(docker_compose_generated PROPERTIES LABELS unit)
