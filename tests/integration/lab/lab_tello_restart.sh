#!/usr/bin/env bash
# Killing flock-tello-bridge (SIGKILL: no goodbye `land`) and restarting it recovers without a stuck
# motor (issue "Hardware bridges", Done when). The killed bridge's guardian process hovers every
# drone at once (a Tello keeps its last rc otherwise: a fresh-clone run once saw two drones close
# to < 0.2 m flying it through the 1.5 s outage); the restarted bridge shakes hands again, does not replay the old TAKEOFF, keeps every drone alive
# and flies the agents' commands again, so no drone auto-lands, lands, or keeps flying a stale rc.
# The TAKEOFF's writer stays alive through the restart, so the old TAKEOFF is still in a live
# writer's transient-local history when the restarted bridge's mission reader matches: a bridge
# that read the mission topic with history would replay it (the emulated Tellos count it).
source "$(dirname "$0")/lib.sh" "$@"
MARK="$WORK/mark"
start_lab --lab-mark-file "$MARK"
takeoff 120
# flock-swarm --attach sends START and records the whole run (kill and restart included).
"$BIN/flock-swarm" --attach --vehicles "$VEHICLES" --duration 21 --out "$RUN" --no-plot "${COMMON[@]}" \
  > "$WORK/swarm.out" 2>&1 &
SWARM=$!
wait_flying_commands 20
wait_mission_t 8 30  # the kill meets the flock as its leader starts travelling (hold_s = 8 s)
KILL_T=$(date +%s.%N)  # taken before the kill: the times measured from it are upper bounds
touch "$MARK"
kill -KILL "${PID[tello-bridge]}"
wait "${PID[tello-bridge]}" 2>/dev/null || true
sleep 1.5  # not a synchronisation: the outage under test, 1.5 s without a bridge (each drone keeps its last rc)
TAKEOFFS_BEFORE=$(py "[sim['vehicle_%d_takeoffs_heard' % i] for i in range(1, $VEHICLES + 1)]")
# shellcheck disable=SC2046
"$BIN/flock-tello-bridge" "${COMMON[@]}" $(tello_args) > "$RUN/logs/tello-bridge-2.log" 2>&1 &
PID[tello-bridge]=$!
RESTART_T=$(date +%s.%N)
wait "$SWARM" || fail "flock-swarm --attach exited $?"
kill -0 "${PID[takeoff-writer]}" 2>/dev/null || fail "the TAKEOFF's writer did not outlive the restart"
wait_rewritten

IDS="range(1, $VEHICLES + 1)"
name() { echo "('leader' if i == 1 else 'agent-%d' % i)"; }
check "'hover guardian: the Tello bridge died' in log('tello-bridge')" "the killed bridge's guardian said it hovered the drones"
check "all(sim['vehicle_%d_hover_after_mark_t_s' % i] - $KILL_T <= 0.5 for i in $IDS)" \
      "every drone hovered (rc 0 0 0 0) within 0.5 s of the kill, a second before the restart"
check "all(sim['vehicle_%d_flight' % i] == 'flying' for i in $IDS)" "every vehicle still flies"
check "all(sim['vehicle_%d_auto_landings' % i] == 0 for i in $IDS)" "no Tello auto-landed (15 s without a command)"
# Stuck motor: a drone still on a stale rc would have heard nothing since the kill. The restarted
# bridge sends each new rc and re-sends an unchanged one every rc_resend_s (1 s, tello_bridge
# README); 0.5 s of slack for a loaded machine and the status file's 0.5 s period.
check "all(sim['vehicle_%d_last_command_age_s' % i] <= 1.0 + 0.5 for i in $IDS)" "every Tello hears the restarted bridge"
check "all(sim['vehicle_%d_rc_changed_t_s' % i] > $RESTART_T + 1.0 for i in $IDS)" \
      "every drone's rc in force keeps changing with the agents' commands after the restart (not stuck)"
check "log('tello-bridge-2').count('handshake_ok') == $VEHICLES" "the restarted bridge shook hands with every drone again"
check "all(n >= 1 for n in $TAKEOFFS_BEFORE) and [sim['vehicle_%d_takeoffs_heard' % i] for i in $IDS] == $TAKEOFFS_BEFORE" \
      "every Tello heard the first bridge's takeoff and none since the restart: the old TAKEOFF was not replayed"
check "'vehicle 1 -> Tello' in log('tello-bridge-2') and ': takeoff' not in log('tello-bridge-2')" \
      "… nor did it log one (its log at info level is there)"
check "all(st($(name))['mode'] == 'FLOCKING' for i in $IDS)" "every agent flocks after the restart"
check "all(sim['vehicle_%d_max_speed_mps' % i] <= 0.35 * 1.2 for i in $IDS)" "no vehicle ever flew faster than v_max (+20 %)"
check "all(sim['vehicle_%d_z_m' % i] > 0.5 for i in $IDS)" "every vehicle at flight altitude"
check "s['unsafe_steps'] == 0 and s['d_min_m'] >= 0.2" "no unsafe step and d_min >= 0.2 m through the kill and the restart"
py "'MEASURED (tello-bridge restart): hover after ' + ', '.join('%.2f' % (sim['vehicle_%d_hover_after_mark_t_s' % i] - $KILL_T) for i in $IDS) + ' s; order %.3f, d_min %.3f m, unsafe %d' % (s['order_mean'], s['d_min_m'], s['unsafe_steps'])"
echo "bridge killed at $KILL_T, restarted at $RESTART_T"
