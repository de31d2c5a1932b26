# flock_msgs/VehicleStatus: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::VehicleStatus.
# topic "vehicle_status": tello_bridge, sim -> monitor.

uint32 id  # DDS key (@key in the IDL; .msg has no keys)
int64 stamp_ns
float64 battery_pct
bool link_ok
bool flying
string<=32 bridge_state
uint32 commands_received
