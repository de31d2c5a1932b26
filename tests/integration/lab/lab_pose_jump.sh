#!/usr/bin/env bash
# A 1 m pose jump (issue 9 item 4, a marker swap): 20 s after every vehicle flies, Motive reports
# vehicle 3 one metre east of where it is, for good. flock-mocap-bridge's jump gate must refuse
# those poses (the body is reported untracked), so vehicle 3's agent never flies on a false pose or
# a spiked velocity: it goes HOLD (pose-lost) within pose_timeout_s and LANDING land_after_s later
# (architecture.md, Failsafes), drifting no more than the frozen-stream bound. The other four keep
# flocking, and no two vehicles come closer than d_min = 0.2 m, vehicle 3 included. 1 mm noise.
LAB_POSE_NOISE_M=0.001  # 1 mm of Motive-like noise per axis (issue 9 item 12)
source "$(dirname "$0")/lib.sh" "$@"
FAULT_AFTER_S=20
JUMPER=3
start_lab --lab-jump-pose "$JUMPER@$FAULT_AFTER_S" --lab-jump-pose-m 1.0
takeoff
ctl start --wait-s 3
wait_for "'fault_t_s' in sim" $((FAULT_AFTER_S + 10)) "vehicle $JUMPER's pose jumped"
wait_for "sim.get('vehicle_${JUMPER}_flight') == 'landed'" 10 "vehicle $JUMPER landed"
sleep 5  # the others fly on

PT=$(failsafe pose_timeout_s)
LA=$(failsafe land_after_s)
SLACK=0.2
J=$JUMPER
OTHERS="[i for i in range(1, $VEHICLES + 1) if i != $J]"
name() { echo "('leader' if i == 1 else 'agent-%d' % i)"; }
check "'vehicle $J: pose jumped' in log('mocap-bridge')" "flock-mocap-bridge's jump gate refused vehicle $J's poses"
check "'FLOCKING -> HOLD (pose-lost)' in events('agent-$J')" "vehicle $J's agent hovered (HOLD, pose-lost)"
check "'HOLD -> LANDING (pose-lost)' in events('agent-$J')" "… and then landed (LANDING, pose-lost)"
check "sim['vehicle_${J}_hover_after_fault_t_s'] - sim['fault_t_s'] <= $PT + $SLACK" \
      "vehicle $J's Tello hovers (rc 0 0 0 0) within pose_timeout_s of the jump"
check "abs(sim['vehicle_${J}_landing_after_fault_t_s'] - sim['fault_t_s'] - ($PT + $LA)) <= $SLACK" \
      "vehicle $J's Tello starts landing pose_timeout_s + land_after_s after the jump"
check "sim['vehicle_${J}_drift_after_fault_m'] <= 0.4" "vehicle $J drifted no more than 0.4 m after the jump"
check "sim['min_separation_after_fault_m'] >= 0.2" "no two vehicles came closer than 0.2 m (every vehicle counted)"
check "all(sim['vehicle_%d_flight' % i] == 'flying' for i in $OTHERS)" "the other vehicles still fly"
# A loaded machine stalls every pose for > pose_timeout_s now and then (a short HOLD for all at once),
# so "unaffected" means: none of the others ever started landing.
check "not any('LANDING' in e for i in $OTHERS for e in events($(name)))" "… and none of them ever started landing"
check "all(sim['vehicle_%d_max_speed_mps' % i] <= 0.5 for i in range(1, $VEHICLES + 1))" \
      "no vehicle ever flew faster than 0.5 m/s (v_max 0.35 m/s plus the Tello model's overshoot)"
py "'MEASURED (1 m pose jump): min separation after the jump %.3f m, vehicle $J drift %.3f m' % (sim['min_separation_after_fault_m'], sim['vehicle_${J}_drift_after_fault_m'])"
