# DDS integration tests: real processes on loopback DDS, one domain id each; they load the CPU,
# so they run serially. Each asserts on the files the processes write. Timeouts leave room for a
# loaded machine (start-up waits up to 30 s for every vehicle).
set(FLOCK_DDS_IT_DIR ${CMAKE_CURRENT_LIST_DIR}/dds)
set(FLOCK_DDS_IT_TESTS
  swarm_forms:200
  kill_agent:180
  leader_restart:180
  pose_loss:140
  estop:140
  bad_samples:140
  duplicate_id:60
  qos_mismatch:60
  leader_pose_loss:140
  sample_loss:120
  estop_clock_skew:90
  arming_and_bad_mode:60
  swarm_killed:90
  swarm_interrupted:90
  unseen_airframe:180
  swarm_beyond_ten:120
  foreign_pose_source:120
  spatial_cells:200
  spatial_cells_traffic:120
  shm_profile:120
)

foreach(entry ${FLOCK_DDS_IT_TESTS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 timeout_s)
  add_test(NAME dds_${name}
    COMMAND bash ${FLOCK_DDS_IT_DIR}/${name}.sh $<TARGET_FILE_DIR:flock-swarm>
            ${CMAKE_CURRENT_BINARY_DIR}/dds_${name})
  set_tests_properties(dds_${name} PROPERTIES LABELS "integration;dds" RUN_SERIAL TRUE TIMEOUT ${timeout_s})
endforeach()

# The loss cases apart. 30 %: every vehicle holds, then lands, nobody collides. 10 %: the flock
# forms and nothing is unsafe. (Before the leader yielded to moving vehicles, a fresh-clone run
# measured d_min 0.226 m, leader against a flocking follower; since, 0.296-0.311 m in three runs.)
set_tests_properties(dds_sample_loss PROPERTIES ENVIRONMENT "LOSS_CASES=30")
add_test(NAME dds_sample_loss_10
  COMMAND bash ${FLOCK_DDS_IT_DIR}/sample_loss.sh $<TARGET_FILE_DIR:flock-swarm> ${CMAKE_CURRENT_BINARY_DIR}/dds_sample_loss_10)
set_tests_properties(dds_sample_loss_10 PROPERTIES LABELS "integration;dds" RUN_SERIAL TRUE TIMEOUT 120
  ENVIRONMENT "LOSS_CASES=10")
