# flock_msgs/MocapPose: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::MocapPose.
# topic "pose": mocap_bridge or sim -> agents, leader.

uint32 id  # DDS key (@key in the IDL; .msg has no keys)
int64 stamp_ns
Vector3 position_enu_m
Quaternion orientation
bool tracking_valid
Vector3 velocity_enu_mps  # Optional: a source that knows the velocity (the sim) fills it; a mocap bridge may not.
bool velocity_valid
