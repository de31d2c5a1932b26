# flock_msgs/UavState: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::UavState.
# topic "state": every agent and the leader -> every agent, monitor.

# Role (IDL enum flock::msg::Role; 4 bytes on the wire)
uint32 ROLE_FOLLOWER=0
uint32 ROLE_LEADER=1

# Mode (IDL enum flock::msg::Mode; 4 bytes on the wire)
uint32 MODE_WAITING=0
uint32 MODE_FLOCKING=1
uint32 MODE_HOLD=2
uint32 MODE_LANDING=3
uint32 MODE_LANDED=4
uint32 MODE_EMERGENCY=5

# Reason (IDL enum flock::msg::Reason; 4 bytes on the wire)
uint32 REASON_NONE=0
uint32 REASON_OPERATOR=1
uint32 REASON_LEADER_LOST=2
uint32 REASON_POSE_LOST=3
uint32 REASON_EMERGENCY_STOP=4
uint32 REASON_LINK_DEGRADED=5

uint32 id  # DDS key (@key in the IDL; .msg has no keys)
uint32 role  # flock::msg::Role
uint32 mode  # flock::msg::Mode
uint32 reason  # flock::msg::Reason
int64 stamp_ns
Vector3 position_enu_m
Vector3 velocity_enu_mps
Vector3 last_input_enu_mps2
uint32 control_seq
uint32[<=32] neighbour_ids
uint32 deadline_misses
uint32 samples_rejected
