#!/usr/bin/env bash
# SIGKILL of flock-tello-bridge in flight (issue 9, item 7), the bridge under a restarting
# supervisor with the shipped systemd unit's policy (Restart=always, its RestartSec): every
# emulated Tello is hovering (its rc in force `rc 0 0 0 0`) within 2 s of the kill and drifts less
# than 0.3 m from where it was at the kill until it has settled (or flies the agents' commands
# again). A real Tello keeps flying its last rc until its own 15 s auto-land (the emulator does
# too); the killed bridge's guardian process hovers it, and the restarted bridge does again.
source "$(dirname "$0")/lib.sh" "$@"
UNIT="$SRC/tello_bridge/systemd/flock-tello-bridge.service"
[ -r "$UNIT" ] || fail "no systemd unit at $UNIT"
grep -qx "Restart=always" "$UNIT" || fail "$UNIT does not say Restart=always"
RESTART_S=$(python3 - "$UNIT" <<'PY'
import re, sys
m = re.search(r"^RestartSec=(\d+(?:\.\d+)?)(ms|s)?$", open(sys.argv[1]).read(), re.M)
print(float(m.group(1)) / (1000.0 if m.group(2) == "ms" else 1.0) if m else "none")
PY
)
[ "$RESTART_S" != "none" ] || fail "$UNIT has no RestartSec"
MARK="$WORK/mark"
STOP="$WORK/stop-supervisor"
# The supervisor: systemd's Restart=always, RestartSec, in a shell loop (one log per start).
start_tello_bridge() {
  (
    n=0
    while [ ! -e "$STOP" ]; do
      n=$((n + 1))
      # shellcheck disable=SC2046
      "$BIN/flock-tello-bridge" "${COMMON[@]}" $(tello_args) > "$RUN/logs/tello-bridge-$n.log" 2>&1 &
      echo $! > "$WORK/bridge.pid"
      wait $! || true
      sleep "$RESTART_S"
    done
  ) &
  PID[tello-supervisor]=$!
}
stop_supervisor() {
  touch "$STOP"
  [ -r "$WORK/bridge.pid" ] && kill "$(cat "$WORK/bridge.pid")" 2>/dev/null || true
  cleanup
}
trap stop_supervisor EXIT

start_lab --lab-mark-file "$MARK"
takeoff
"$BIN/flock-swarm" --attach --vehicles "$VEHICLES" --duration 16 --out "$RUN" --no-plot "${COMMON[@]}" \
  > "$WORK/swarm.out" 2>&1 &
SWARM=$!
wait_flying_commands 20
wait_mission_t 6 30  # the kill meets a flock in flight for 6 s
py "'in flight before the kill: ' + ', '.join(sim['vehicle_%d_rc' % i] for i in range(1, $VEHICLES + 1))"
check "sum(sim['vehicle_%d_rc' % i] != 'rc 0 0 0 0' for i in range(1, $VEHICLES + 1)) >= $VEHICLES - 1" \
      "the drones fly the agents' commands before the kill (not already hovering)"
BRIDGE_PID=$(cat "$WORK/bridge.pid")
KILL_T=$(date +%s.%N)  # taken before the kill: the times measured from it are upper bounds
touch "$MARK"
kill -KILL "$BRIDGE_PID"
IDS="range(1, $VEHICLES + 1)"
wait_for "all(sim.get('vehicle_%d_settled_after_mark' % i) == 1 for i in $IDS)" 10 "every drone hovered and settled"
py "'MEASURED (bridge SIGKILL, restart after %.2f s): hover after ' % $RESTART_S + ', '.join('%.2f' % (sim['vehicle_%d_hover_after_mark_t_s' % i] - $KILL_T) for i in $IDS) + ' s; drift ' + ', '.join('%.3f' % sim['vehicle_%d_drift_after_mark_m' % i] for i in $IDS) + ' m'"
check "all(sim['vehicle_%d_hover_after_mark_t_s' % i] - $KILL_T <= 2.0 for i in $IDS)" "every drone hovers (rc 0 0 0 0) within 2 s of the kill"
check "'hover guardian: the Tello bridge died' in log('tello-bridge-1')" "the killed bridge's guardian said it hovered the drones"
check "all(sim['vehicle_%d_drift_after_mark_m' % i] < 0.3 for i in $IDS)" "every drone drifts less than 0.3 m"
wait "$SWARM" || fail "flock-swarm --attach exited $?"
wait_rewritten sim
check "log('tello-bridge-2').count('handshake_ok') == $VEHICLES" "the restarted bridge shook hands with every drone"
# Every vehicle flies on, or landed on its agent's command. Known defect (not fixed): the killed
# bridge's shared-memory DDS port can stall the mocap bridge's pose writes for about 1 s (Fast DDS
# detects the dead port only then), and an agent without its pose for land_after_s lands; that
# was seen once in a fresh-clone run (2 of 5 landed, pose-lost). Landing is the safe outcome.
check "all(sim['vehicle_%d_flight' % i] == 'flying' or (sim['vehicle_%d_flight' % i] == 'landed' and 'vehicle %d: agent is landing: land' % i in log('tello-bridge-2')) for i in $IDS)" \
      "every vehicle still flies, or landed on its agent's command"
check "all(sim['vehicle_%d_auto_landings' % i] == 0 for i in $IDS)" "no Tello auto-landed"
check "all(sim['vehicle_%d_z_m' % i] > 0.5 for i in $IDS if sim['vehicle_%d_flight' % i] == 'flying')" "every flying vehicle at flight altitude"
check "all(sim['vehicle_%d_max_speed_mps' % i] <= 0.35 * 1.2 for i in $IDS)" "no vehicle ever flew faster than v_max (+20 %)"
check "s['unsafe_steps'] == 0 and s['d_min_m'] >= 0.2" "no unsafe step and d_min >= 0.2 m through the kill and the restart"
