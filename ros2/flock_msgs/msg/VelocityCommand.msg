# flock_msgs/VelocityCommand: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::VelocityCommand.
# topic "velocity_command": agent, leader -> sim or tello_bridge.

# Mode (IDL enum flock::msg::Mode; 4 bytes on the wire)
uint32 MODE_WAITING=0
uint32 MODE_FLOCKING=1
uint32 MODE_HOLD=2
uint32 MODE_LANDING=3
uint32 MODE_LANDED=4
uint32 MODE_EMERGENCY=5

uint32 id  # DDS key (@key in the IDL; .msg has no keys)
int64 stamp_ns
int64 pose_stamp_ns  # stamp of the pose sample this command was computed from
Vector3 velocity_enu_mps  # v*
Vector3 input_ff_enu_mps2  # u* feed-forward
float64 yaw_rate_radps
uint32 mode  # flock::msg::Mode; MODE_LANDING: land; MODE_EMERGENCY: motors off
