# The paper's simulation claims, checked on a 10-seed comparison (a few seconds).
find_program(FLOCK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FLOCK_PYTHON3)
  find_program(FLOCK_PYTHON3 python3 REQUIRED)
endif()
set(out ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME paper_claims_tuned
         COMMAND sh -c "'$<TARGET_FILE:flock-experiment>' compare --scenario paper-sim --preset paper-tuned --seeds 10 --out '${out}/tuned' > /dev/null && '${FLOCK_PYTHON3}' '${CMAKE_CURRENT_SOURCE_DIR}/check_claims.py' '${out}/tuned/comparison.json'")
add_test(NAME paper_literal_stalls
         COMMAND sh -c "'$<TARGET_FILE:flock-experiment>' compare --scenario paper-sim --preset paper-literal --seeds 10 --controllers mrf --out '${out}/literal' > /dev/null && '${FLOCK_PYTHON3}' '${CMAKE_CURRENT_SOURCE_DIR}/check_literal_stall.py' '${out}/literal/comparison.json'")
set_tests_properties(paper_claims_tuned paper_literal_stalls PROPERTIES LABELS reproduction TIMEOUT 300)
# The paper's flight figures (issue "Hardware bridges") on the Tello response model, in-process,
# on every one of 10 seeds; the virtual-lab test lab_flight checks the same figures through DDS
# and both bridges.
add_test(NAME paper_flight_figures
         COMMAND sh -c "'$<TARGET_FILE:flock-experiment>' compare --scenario paper-flight --preset experiment --seeds 10 --controllers mrf --no-timing --out '${out}/flight' > /dev/null && '${FLOCK_PYTHON3}' '${CMAKE_CURRENT_SOURCE_DIR}/check_flight.py' '${out}/flight'")
set_tests_properties(paper_flight_figures PROPERTIES LABELS reproduction TIMEOUT 300)
# The same flight seen through motion capture with 1 mm of white noise per axis at 120 Hz and
# flock-mocap-bridge's velocity estimator (issue 9 item 12): every seed forms, order >= 0.95 after
# formation and |d_avg - d_t| <= 5 cm. The virtual-lab test lab_flight flies the same through DDS.
add_test(NAME paper_flight_mocap_noise
         COMMAND sh -c "'$<TARGET_FILE:flock-experiment>' compare --scenario paper-flight --preset experiment --seeds 10 --controllers mrf --no-timing --mocap-noise-m 0.001 --out '${out}/flight_noise' > /dev/null && '${FLOCK_PYTHON3}' '${CMAKE_CURRENT_SOURCE_DIR}/check_flight.py' '${out}/flight_noise' 0.95")
set_tests_properties(paper_flight_mocap_noise PROPERTIES LABELS reproduction TIMEOUT 300)
