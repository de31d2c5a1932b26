# flock_msgs/MissionCommand: generated from idl/flock_msgs.idl by scripts/idl_to_ros2_msg.py.
# Do not edit; regenerate. Same fields, order and wire layout as flock::msg::MissionCommand.
# topic "mission_command": operator tool -> everyone (reliable).

# MissionKind (IDL enum flock::msg::MissionKind; 4 bytes on the wire)
uint32 MISSION_TAKEOFF=0
uint32 MISSION_START=1
uint32 MISSION_HOLD=2
uint32 MISSION_LAND=3
uint32 MISSION_EMERGENCY_STOP=4
uint32 MISSION_JOG=5

uint32 target_id  # DDS key (@key in the IDL; .msg has no keys); 0 = all
uint32 kind  # flock::msg::MissionKind
int64 stamp_ns
uint32 seq
Vector3 jog_velocity_enu_mps  # MISSION_JOG only
float64 jog_duration_s  # MISSION_JOG only
