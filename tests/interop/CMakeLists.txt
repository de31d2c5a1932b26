# Interop tests (label `interop`): Eclipse Cyclone DDS (Debian's cyclonedds-dev and
# cyclonedds-tools) as a second vendor in a running swarm. flock-cyclone-peer is a C program whose
# types idlc generates from idl/flock_msgs.idl (plain names) or, for flock-cyclone-peer-ros2, from
# the ROS 2 package's .msg files (ROS 2 names). interop.sh runs it against flock-swarm and scans
# the swarm's discovery traffic for type information (scan_rtps.py). Without Cyclone DDS the
# interop tests are left out with a STATUS message; the .msg check needs only python3.
add_test(NAME ros2_msgs_match_idl
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/idl_to_ros2_msg.py --check)
set_tests_properties(ros2_msgs_match_idl PROPERTIES LABELS "unit;interop" TIMEOUT 30)
add_test(NAME interop_rtps_scan_selftest
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scan_rtps.py --self-test)
set_tests_properties(interop_rtps_scan_selftest PROPERTIES LABELS "unit;interop" TIMEOUT 30)

find_package(CycloneDDS 0.10 CONFIG QUIET)
find_program(FLOCK_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT FLOCK_IDLC)
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: the interop tests are skipped; "
                 "scripts/install-deps.sh installs them")
  return()
endif()
enable_language(C)

set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${gen}/plain/flock_msgs.c ${gen}/plain/flock_msgs.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/plain
  COMMAND ${FLOCK_IDLC} -x final -o ${gen}/plain ${PROJECT_SOURCE_DIR}/idl/flock_msgs.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/flock_msgs.idl
  COMMENT "idlc idl/flock_msgs.idl (Cyclone DDS, plain names)"
  VERBATIM)
file(GLOB flock_ros2_msgs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ros2/flock_msgs/msg/*.msg)
add_custom_command(
  OUTPUT ${gen}/ros2/flock_msgs_ros2.c ${gen}/ros2/flock_msgs_ros2.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/ros2
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/msg_to_dds_idl.py ${PROJECT_SOURCE_DIR}/ros2/flock_msgs/msg
          ${gen}/ros2/flock_msgs_ros2.idl
  COMMAND ${FLOCK_IDLC} -x final -o ${gen}/ros2 ${gen}/ros2/flock_msgs_ros2.idl
  DEPENDS ${flock_ros2_msgs} ${CMAKE_CURRENT_SOURCE_DIR}/msg_to_dds_idl.py
  COMMENT "idlc ros2/flock_msgs/msg/*.msg (Cyclone DDS, ROS 2 names)"
  VERBATIM)

add_executable(flock-cyclone-peer cyclone_peer.c ${gen}/plain/flock_msgs.c)
target_include_directories(flock-cyclone-peer PRIVATE ${gen}/plain)
add_executable(flock-cyclone-peer-ros2 cyclone_peer.c ${gen}/ros2/flock_msgs_ros2.c)
target_include_directories(flock-cyclone-peer-ros2 PRIVATE ${gen}/ros2)
target_compile_definitions(flock-cyclone-peer-ros2 PRIVATE FLOCK_ROS2_NAMES)
foreach(t flock-cyclone-peer flock-cyclone-peer-ros2)
  target_link_libraries(${t} PRIVATE CycloneDDS::ddsc m)
  set_target_properties(${t} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
endforeach()

# NAMES:PROFILE:DOMAIN (each test its own domain; FLOCK_TEST_DOMAIN_SHIFT moves them all).
foreach(entry plain:loopback:141 plain:udp_only:142 ros2:loopback:143 ros2:udp_only:144)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 names)
  list(GET parts 1 profile)
  list(GET parts 2 domain)
  set(name interop_cyclone_${names}_${profile})
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop.sh ${names} ${profile} ${domain}
            $<TARGET_FILE_DIR:flock-swarm> $<TARGET_FILE_DIR:flock-cyclone-peer> ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(${name} PROPERTIES LABELS "interop;dds" RUN_SERIAL TRUE TIMEOUT 90 SKIP_RETURN_CODE 77)
endforeach()
