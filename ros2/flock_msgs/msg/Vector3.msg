# flock_msgs/Vector3: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::Vector3.

float64 x
float64 y
float64 z
