# flock_msgs/SwarmMetrics: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::SwarmMetrics.
# topic "metrics": monitor -> anyone.

int64 stamp_ns
float64 t_s
uint32 vehicles
float64 order
float64 d_min_m
float64 d_avg_m
float64 d_max_m
float64 effort_mps2
uint32 unsafe_count
