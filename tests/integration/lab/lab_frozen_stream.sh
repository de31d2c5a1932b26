#!/usr/bin/env bash
# A frozen Motive stream (issue 9 item 4): 20 s after every vehicle flies, the emulated Motive
# keeps sending, but always its last frame (same frame number, timestamp and poses), as a hung
# Motive does. flock-mocap-bridge must not take that for a live stream: frames whose frame number
# and time do not advance are dropped, so every agent and the leader lose their pose and go HOLD
# (pose-lost) within pose_timeout_s and LANDING land_after_s later (architecture.md, Failsafes);
# no vehicle drifts off and no two vehicles come closer than d_min = 0.2 m (the issue's safety
# distance), the stopped vehicles included. Poses carry 1 mm noise (lib.sh).
LAB_POSE_NOISE_M=0.001  # 1 mm of Motive-like noise per axis (issue 9 item 12)
source "$(dirname "$0")/lib.sh" "$@"
FAULT_AFTER_S=20
start_lab --lab-freeze-pose "0@$FAULT_AFTER_S"
takeoff
ctl start --wait-s 3
wait_for "'fault_t_s' in sim" $((FAULT_AFTER_S + 10)) "the NatNet stream froze"
wait_for "sim.get('landed') == $VEHICLES" 10 "every vehicle landed"
wait_rewritten

PT=$(failsafe pose_timeout_s)
LA=$(failsafe land_after_s)
SLACK=0.2  # one agent period, the rc rate limit, DDS/UDP on loopback, the 5 ms physics step
IDS="range(1, $VEHICLES + 1)"
name() { echo "('leader' if i == 1 else 'agent-%d' % i)"; }
check "\"natnet stream frozen\" in events('sim')" "the emulated Motive froze (kept sending its last frame)"
check "'dropped: frame number does not advance' in log('mocap-bridge')" "flock-mocap-bridge dropped the repeated frames"
check "all('FLOCKING -> HOLD (pose-lost)' in events($(name)) for i in $IDS)" "every vehicle's agent hovered (HOLD, pose-lost)"
check "all('HOLD -> LANDING (pose-lost)' in events($(name)) for i in $IDS)" "… and then landed (LANDING, pose-lost)"
check "all(sim['vehicle_%d_hover_after_fault_t_s' % i] - sim['fault_t_s'] <= $PT + $SLACK for i in $IDS)" \
      "every Tello hovers (rc 0 0 0 0) within pose_timeout_s of the freeze"
check "all(sim['vehicle_%d_hover_after_fault_t_s' % i] < sim['vehicle_%d_landing_after_fault_t_s' % i] for i in $IDS)" \
      "every Tello hovered before it landed"
check "all(abs(sim['vehicle_%d_landing_after_fault_t_s' % i] - sim['fault_t_s'] - ($PT + $LA)) <= $SLACK for i in $IDS)" \
      "every Tello starts landing pose_timeout_s + land_after_s after the freeze"
# At most v_max (0.35 m/s) for pose_timeout_s plus the Tello model's delay (0.3 s) and lag
# (0.35 s) and the slack: 0.35 * (0.1 + 0.3 + 0.35 + 0.2) = 0.33 m; 0.4 m allowed.
check "all(sim['vehicle_%d_drift_after_fault_m' % i] <= 0.4 for i in $IDS)" "no vehicle drifted more than 0.4 m after the freeze"
check "sim['min_separation_after_fault_m'] >= 0.2" "no two vehicles came closer than 0.2 m (every vehicle counted)"
check "all(sim['vehicle_%d_flight' % i] == 'landed' for i in $IDS)" "every vehicle is on the ground"
py "'MEASURED (frozen stream): min separation after the freeze %.3f m, largest drift %.3f m' % (sim['min_separation_after_fault_m'], max(sim['vehicle_%d_drift_after_fault_m' % i] for i in $IDS))"
