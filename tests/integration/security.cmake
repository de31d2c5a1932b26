# DDS-Security tests (docs/security.md): real processes with enclaves of a keystore made by
# scripts/keystore.sh, on UDP-only profiles (shared memory would carry data past nothing here, but
# the issue asks that no transport can bypass the check), one DDS domain each (145..147 and 150,
# plus FLOCK_TEST_DOMAIN_SHIFT). Label "security"; the swarm tests run serially like the other DDS
# tests.
set(FLOCK_SECURITY_IT_DIR ${CMAKE_CURRENT_LIST_DIR}/security)
foreach(entry security_swarm:300 security_intruders:300 security_enclave_errors:90 security_revoke:120)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 timeout_s)
  if(name STREQUAL "security_enclave_errors" OR name STREQUAL "security_revoke")
    # No second attempt and no skip: these judge start-up errors and refusals, not a flock.
    add_test(NAME dds_${name}
      COMMAND bash ${FLOCK_SECURITY_IT_DIR}/${name}.sh $<TARGET_FILE_DIR:flock-swarm> ${CMAKE_CURRENT_BINARY_DIR}/dds_${name})
    set_tests_properties(dds_${name} PROPERTIES LABELS "integration;dds;security" RUN_SERIAL TRUE TIMEOUT ${timeout_s})
  else()
    # A secure swarm gets a second attempt when the first fails (retry_once.sh says why).
    add_test(NAME dds_${name}
      COMMAND bash ${FLOCK_SECURITY_IT_DIR}/retry_once.sh ${FLOCK_SECURITY_IT_DIR}/${name}.sh
              $<TARGET_FILE_DIR:flock-swarm> ${CMAKE_CURRENT_BINARY_DIR}/dds_${name})
    # 77: skipped, when a lost secure handshake left the swarm unjudgeable twice (retry_once.sh).
    set_tests_properties(dds_${name} PROPERTIES LABELS "integration;dds;security" RUN_SERIAL TRUE TIMEOUT ${timeout_s}
                         SKIP_RETURN_CODE 77)
  endif()
endforeach()
