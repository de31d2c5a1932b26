# Virtual-lab integration tests: flock-sim --emulate-lab with both bridge executables, the leader
# and the agents as real processes on loopback (UDP on 127.0.0.0/8, DDS on its own domain per
# test: 131..137, 109, 128). They load the CPU, so they run serially. Each asserts on the files written.
# A timeout is a safety net above the sum of the bounded waits inside the test, so a slow stage
# fails with its own message instead of a bare timeout.
# Included from tests/integration/CMakeLists.txt (DDS builds only).
if(TARGET flock-sim AND TARGET flock-mocap-bridge AND TARGET flock-tello-bridge AND TARGET flock-swarm)
  set(FLOCK_LAB_IT_DIR ${CMAKE_CURRENT_LIST_DIR}/lab)
  set(FLOCK_LAB_IT_TESTS
    lab_flight:131:180
    lab_natnet_loss:132:150
    lab_tello_restart:133:150
    lab_frozen_stream:134:120
    lab_pose_jump:135:120
    lab_frozen_body:136:120
    lab_estop:109:120
    lab_bridge_killed:128:120
  )
  foreach(entry ${FLOCK_LAB_IT_TESTS})
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 name)
    list(GET parts 1 domain)
    list(GET parts 2 timeout_s)
    if(EXISTS ${FLOCK_LAB_IT_DIR}/${name}.sh)
      add_test(NAME ${name}
        COMMAND bash ${FLOCK_LAB_IT_DIR}/${name}.sh $<TARGET_FILE_DIR:flock-swarm>
                ${CMAKE_CURRENT_BINARY_DIR}/${name} ${domain})
      set_tests_properties(${name} PROPERTIES LABELS "integration;lab" RUN_SERIAL TRUE TIMEOUT ${timeout_s})
    endif()
  endforeach()
  # Issue 12 against emulated Tellos: a secure lab and its intruders (docs/security.md).
  add_test(NAME lab_security_intruders
    COMMAND bash ${FLOCK_LAB_IT_DIR}/lab_security_intruders.sh
            $<TARGET_FILE_DIR:flock-swarm> ${CMAKE_CURRENT_BINARY_DIR}/lab_security_intruders 137)
  set_tests_properties(lab_security_intruders PROPERTIES LABELS "integration;lab;security" RUN_SERIAL TRUE
                       TIMEOUT 300)
endif()
# The virtual lab refuses addresses outside 127.0.0.0/8 before it opens a socket, so it can never
# answer on a real lab network (the brief: loopback only).
if(TARGET flock-sim)
  add_test(NAME lab_refuses_non_loopback
    COMMAND flock-sim --emulate-lab --vehicles 2 --lab-tello-base-ip 192.168.10.0)
  set_tests_properties(lab_refuses_non_loopback PROPERTIES LABELS "integration;lab" TIMEOUT 10
    PASS_REGULAR_EXPRESSION "is not a loopback address")
  add_test(NAME lab_refuses_leaving_loopback
    COMMAND flock-sim --emulate-lab --vehicles 5 --lab-tello-base-ip 127.255.255.254)
  set_tests_properties(lab_refuses_leaving_loopback PROPERTIES LABELS "integration;lab" TIMEOUT 10
    PASS_REGULAR_EXPRESSION "leaves 127.0.0.0/8")
endif()
