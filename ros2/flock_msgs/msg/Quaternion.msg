# flock_msgs/Quaternion: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::Quaternion.

float64 x
float64 y
float64 z
float64 w
