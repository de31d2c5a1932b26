# Multi-host DDS tests (root: network namespaces + veth + bridge, UDP only). Exit 77 = skipped.
foreach(mode multicast discovery-server)
  add_test(NAME dds_multihost_${mode}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/multihost.sh ${mode} $<TARGET_FILE_DIR:flock-swarm>
            ${CMAKE_CURRENT_BINARY_DIR}/dds_multihost_${mode})
  set_tests_properties(dds_multihost_${mode} PROPERTIES
    LABELS "multihost;dds" RUN_SERIAL TRUE TIMEOUT 150 SKIP_RETURN_CODE 77)
endforeach()
# With DDS-Security and an intruder host; no second attempt: a stalled handshake is healed by the
# processes themselves (docs/security.md). Skipped (77) only without root or iproute2.
add_test(NAME dds_multihost_secure
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/multihost.sh secure $<TARGET_FILE_DIR:flock-swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/dds_multihost_secure)
set_tests_properties(dds_multihost_secure PROPERTIES
  LABELS "multihost;dds;security" RUN_SERIAL TRUE TIMEOUT 330 SKIP_RETURN_CODE 77)
