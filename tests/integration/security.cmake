# DDS-Security tests (docs/security.md): real processes with enclaves of a keystore made by
# scripts/keystore.sh, on UDP-only profiles (shared memory would carry data past nothing here, but
# the issue asks that no transport can bypass the check), one DDS domain each (145..147, 150..152,
# plus FLOCK_TEST_DOMAIN_SHIFT). Label "security"; the swarm tests run serially like the other DDS
# tests.
set(FLOCK_SECURITY_IT_DIR ${CMAKE_CURRENT_LIST_DIR}/security)
# No test here is retried or skipped: a stalled handshake is healed by the processes
# themselves (Participant::recreate), and a test that fails is a failure.
foreach(entry security_swarm:300 security_intruders:300 security_enclave_errors:90 security_revoke:120
        security_stalled_pair:240 security_recovery:200)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 timeout_s)
  add_test(NAME dds_${name}
    COMMAND bash ${FLOCK_SECURITY_IT_DIR}/${name}.sh $<TARGET_FILE_DIR:flock-swarm> ${CMAKE_CURRENT_BINARY_DIR}/dds_${name})
  set_tests_properties(dds_${name} PROPERTIES LABELS "integration;dds;security" RUN_SERIAL TRUE TIMEOUT ${timeout_s})
endforeach()
