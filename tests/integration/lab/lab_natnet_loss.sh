#!/usr/bin/env bash
# Stopping the NatNet stream makes every vehicle hover and then land (issue "Hardware bridges",
# Done when). The emulated Motive stops 20 s after every vehicle flies (the leader's path holds for
# hold_s = 8 s, then moves at 0.12 m/s, so the flock is travelling); with no pose, every agent and
# the leader go HOLD (pose-lost) within pose_timeout_s and LANDING land_after_s later
# (architecture.md, Failsafes); flock-tello-bridge turns that into rc 0 0 0 0 and then `land`, and
# the emulated Tellos hover, then land, without flying off.
source "$(dirname "$0")/lib.sh" "$@"
STOP_AFTER_S=20
start_lab --lab-stop-natnet-after-s "$STOP_AFTER_S"
takeoff
record_sim_positions
ctl start --wait-s 3
wait_for "'natnet_stopped_t_s' in sim" $((STOP_AFTER_S + 5)) "the NatNet stream stopped"
wait_for "sim.get('landed') == $VEHICLES" 10 "every vehicle landed"
wait_rewritten

PT=$(failsafe pose_timeout_s)
LA=$(failsafe land_after_s)
# Transport allowance on top of the failsafe times: one control period (0.02 s) of the agent, the
# bridge's rc rate limit (0.05 s), DDS and UDP on loopback and the sim's 5 ms physics step.
SLACK=0.2
IDS="range(1, $VEHICLES + 1)"
name() { echo "('leader' if i == 1 else 'agent-%d' % i)"; }
check "sim['vehicle_1_speed_at_stop_mps'] >= 0.05" "the flock was travelling when the stream stopped"
check "all('FLOCKING -> HOLD (pose-lost)' in events($(name)) for i in $IDS)" "every vehicle's agent hovered (HOLD, pose-lost)"
check "all('HOLD -> LANDING (pose-lost)' in events($(name)) for i in $IDS)" "… and then landed (LANDING, pose-lost)"
check "all(sim['vehicle_%d_hover_after_stop_t_s' % i] - sim['natnet_stopped_t_s'] <= $PT + $SLACK for i in $IDS)" \
      "every Tello hovers (rc 0 0 0 0) within pose_timeout_s of the stream stop"
check "all(sim['vehicle_%d_hover_after_stop_t_s' % i] < sim['vehicle_%d_landing_after_stop_t_s' % i] for i in $IDS)" \
      "every Tello hovered before it landed"
check "all(abs(sim['vehicle_%d_landing_after_stop_t_s' % i] - sim['natnet_stopped_t_s'] - ($PT + $LA)) <= $SLACK for i in $IDS)" \
      "every Tello starts landing pose_timeout_s + land_after_s after the stream stop"
# Never fly off: at most v_max (0.35 m/s) for pose_timeout_s plus the Tello model's delay (0.3 s)
# and lag (0.35 s) and the slack, i.e. 0.35 * (0.1 + 0.3 + 0.35 + 0.2) = 0.33 m; 0.4 m allowed.
check "all(sim['vehicle_%d_drift_after_stop_m' % i] <= 0.4 for i in $IDS)" "no vehicle drifted more than 0.4 m after the stop"
check "all(sim['vehicle_%d_flight' % i] == 'landed' for i in $IDS)" "every vehicle is on the ground"
check "'no NatNet frame' in log('mocap-bridge')" "flock-mocap-bridge reported the lost stream"
# Every airframe, from the sim's own positions (no node under test reports them), from takeoff to
# the last landing: >= 0.2 m apart (lab_flight's bound), through the hover and the landing.
check "len(sim_pairs()) > 10" "the sim's positions were sampled"
check "min(sim_pairs()) >= 0.2" "every airborne pair >= 0.2 m apart throughout (sim positions)"
