# flock_msgs: the flock swarm's topic types as a ROS 2 interface package (colcon build in a ROS 2
# workspace; not part of the flock build). The .msg files are generated from idl/flock_msgs.idl by
# scripts/idl_to_ros2_msg.py; the ctest `ros2_msgs_match_idl` checks that they still match.
cmake_minimum_required(VERSION 3.8)
project(flock_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Vector3.msg"
  "msg/Quaternion.msg"
  "msg/MocapPose.msg"
  "msg/UavState.msg"
  "msg/VelocityCommand.msg"
  "msg/MissionCommand.msg"
  "msg/SwarmMetrics.msg"
  "msg/VehicleStatus.msg"
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
