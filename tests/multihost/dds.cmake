# Multi-host DDS tests (root: network namespaces + veth + bridge, UDP only). Exit 77 = skipped.
foreach(mode multicast discovery-server)
  add_test(NAME dds_multihost_${mode}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/multihost.sh ${mode} $<TARGET_FILE_DIR:flock-swarm>
            ${CMAKE_CURRENT_BINARY_DIR}/dds_multihost_${mode})
  set_tests_properties(dds_multihost_${mode} PROPERTIES
    LABELS "multihost;dds" RUN_SERIAL TRUE TIMEOUT 150 SKIP_RETURN_CODE 77)
endforeach()
