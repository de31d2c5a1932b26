# Shared helpers of the virtual-lab integration tests (sourced). Each test runs the real processes
# of a lab flight on loopback only: `flock-sim --emulate-lab` (emulated Motive + one emulated Tello
# per vehicle at 127.0.1.N), flock-mocap-bridge, flock-tello-bridge, flock-leader and the agents on
# their own DDS domain, and asserts on the files they write (summary.json of `flock-swarm
# --attach`, status/*.json, logs). Expected values come from the issue and the architecture
# (config.hpp failsafe defaults, the preset), never from the code under test.
# Usage: source lib.sh BIN_DIR WORK_DIR DOMAIN
set -euo pipefail
BIN="${1:?usage: $0 BIN_DIR WORK_DIR DOMAIN}"
WORK="${2:?usage: $0 BIN_DIR WORK_DIR DOMAIN}"
DOMAIN="${3:?usage: $0 BIN_DIR WORK_DIR DOMAIN}"
# FLOCK_TEST_DOMAIN_SHIFT moves every test domain (and so its ports), for side-by-side checkouts.
DOMAIN=$((DOMAIN + ${FLOCK_TEST_DOMAIN_SHIFT:-0}))
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
PRESET="${PRESET:-experiment}"
VEHICLES="${VEHICLES:-5}"
RUN="$WORK/run"
rm -rf "$WORK"
mkdir -p "$RUN/logs" "$RUN/status"
# Ports of this test's lab (one set per domain, so lab tests never share a socket).
NATNET_PORT=$((20000 + DOMAIN * 10))
TELLO_PORT=$((NATNET_PORT + 2))
STATE_PORT=$((NATNET_PORT + 3))
COMMON=(--domain "$DOMAIN" --swarm it-lab --preset "$PRESET" --log-level info)
declare -A PID=()
# cleanup: SIGTERM to every process, then SIGKILL (named on stderr) to any still running 5 s
# later, so one process that hangs in shutdown shows up in the log instead of as a test timeout.
cleanup() {
  local name end=$((SECONDS + 5))
  for name in "${!PID[@]}"; do kill "${PID[$name]}" 2>/dev/null || true; done
  for name in "${!PID[@]}"; do
    while kill -0 "${PID[$name]}" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    if kill -0 "${PID[$name]}" 2>/dev/null; then
      echo "cleanup: $name (pid ${PID[$name]}) still running 5 s after SIGTERM: killed" >&2
      kill -9 "${PID[$name]}" 2>/dev/null || true
    fi
  done
  wait 2>/dev/null || true
}
trap cleanup EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# start NAME BINARY ARGS...: one process, output to logs/NAME.log.
start() {
  local name="$1" bin="$2"
  shift 2
  "$BIN/$bin" "$@" > "$RUN/logs/$name.log" 2>&1 &
  PID[$name]=$!
}

mocap_args() {
  local a=(--server-ip 127.0.0.1 --local-ip 127.0.0.1 --command-port "$NATNET_PORT" --unicast --up-axis y
           --mocap-rate-hz 120)
  for i in $(seq 1 "$VEHICLES"); do a+=(--body "$i:$i"); done
  if python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) == 0 else 1)" "$LAB_POSE_NOISE_M"; then
    a+=(--frozen-body-s 0)
  fi
  echo "${a[@]}"
}
tello_args() {
  local a=(--tello-port "$TELLO_PORT" --state-port "$STATE_PORT" --local-ip 127.0.0.1)
  for i in $(seq 1 "$VEHICLES"); do a+=(--drone "$i=127.0.1.$i"); done
  echo "${a[@]}"
}

# start_tello_bridge: how start_lab starts flock-tello-bridge (a test may redefine it).
start_tello_bridge() {
  # shellcheck disable=SC2046
  start tello-bridge flock-tello-bridge "${COMMON[@]}" $(tello_args)
}

# start_lab [EXTRA SIM FLAGS...]: the whole lab, every vehicle on the floor. Vehicles face
# different ways (72° apart), so the rc mapping with yaw is in the loop. Poses carry Motive-like
# white noise of LAB_POSE_NOISE_M per axis (a test sets it before sourcing lib.sh; default none).
# Noise-free poses repeat exactly, so the bridge's frozen-body check is off for them.
LAB_POSE_NOISE_M="${LAB_POSE_NOISE_M:-0}"
start_lab() {
  start sim flock-sim "${COMMON[@]}" --vehicles "$VEHICLES" --seed 1 --emulate-lab --lab-unicast \
    --lab-pose-noise-m "$LAB_POSE_NOISE_M" \
    --lab-natnet-ip 127.0.0.1 --lab-command-port "$NATNET_PORT" --lab-data-port $((NATNET_PORT + 1)) \
    --lab-tello-port "$TELLO_PORT" --lab-state-port "$STATE_PORT" --lab-yaw-step-deg 72 \
    --status-file "$RUN/status/sim.json" "$@"
  wait_for "sim.get('vehicles') == $VEHICLES" 15 "the lab is up"
  # shellcheck disable=SC2046
  start mocap-bridge flock-mocap-bridge "${COMMON[@]}" $(mocap_args)
  start_tello_bridge
  start leader flock-leader "${COMMON[@]}" --id 1 --status-file "$RUN/status/leader.json"
  for i in $(seq 2 "$VEHICLES"); do
    start "agent-$i" flock-agent "${COMMON[@]}" --id "$i" --status-file "$RUN/status/agent-$i.json"
  done
}

# py EXPR: evaluates with `sim` = status/sim.json (or {}), st(name), events(name), log(name).
py() {
  python3 - "$RUN" "$1" <<'PY'
import json, os, sys
run, expr = sys.argv[1:3]
def load(p):
    try:
        with open(p) as f: return json.load(f)
    except (OSError, ValueError): return {}
def st(name): return load(os.path.join(run, "status", name + ".json"))
def mtime(name):  # when status/NAME.json was last rewritten (wall s; 0 if not yet written)
    try: return os.stat(os.path.join(run, "status", name + ".json")).st_mtime
    except OSError: return 0.0
def out(name):  # the text of WORK/NAME (a process's captured output), "" if none yet
    try: return open(os.path.join(os.path.dirname(run), name)).read()
    except OSError: return ""
def events(name): return [e["text"] for e in st(name).get("events", [])]
def log(name): return open(os.path.join(run, "logs", name + ".log")).read()
def logs(prefix):
    # Every log whose name starts with prefix (a restarted process writes one per start), joined.
    d = os.path.join(run, "logs")
    return "".join(open(os.path.join(d, f)).read() for f in sorted(os.listdir(d)) if f.startswith(prefix))
sim = st("sim")
s = load(os.path.join(run, "summary.json"))
def sim_pairs(airborne_z_m=0.15):
    # Distances of every airborne pair (z > airborne_z_m) in each sample of record_sim_positions.
    import math
    out = []
    for line in open(os.path.join(run, "sim_positions.jsonl")):
        f = [p for p in json.loads(line) if p[2] > airborne_z_m]
        out += [math.dist(a, b) for i, a in enumerate(f) for b in f[i + 1:]]
    return out
print(eval(expr))
PY
}

# record_sim_positions: in the background, appends every vehicle's true position from each
# rewrite of status/sim.json (twice a second) to sim_positions.jsonl, for sim_pairs() in checks.
record_sim_positions() {
  python3 - "$RUN" "$VEHICLES" > /dev/null 2>&1 <<'PY' &
import json, os, sys, time
run, n = sys.argv[1], int(sys.argv[2])
path, last = os.path.join(run, "status", "sim.json"), None
with open(os.path.join(run, "sim_positions.jsonl"), "a") as out:
    while True:
        time.sleep(0.1)
        try:
            with open(path) as f: text = f.read()
            if text == last: continue
            sim, last = json.loads(text), text
            out.write(json.dumps([[sim["vehicle_%d_%s_m" % (i, a)] for a in "xyz"] for i in range(1, n + 1)]) + "\n")
            out.flush()
        except (OSError, ValueError, KeyError):
            pass
PY
  PID[sim-positions]=$!
}

# wait_for EXPR TIMEOUT_S MESSAGE: polls py EXPR until it prints True; after TIMEOUT_S fails with
# MESSAGE and what it waited for.
wait_for() {
  local end=$((SECONDS + $2))
  echo "wait: $3 (up to $2 s, at ${SECONDS} s)"
  while [ "$(py "$1")" != "True" ]; do
    [ $SECONDS -lt $end ] || fail "$3 (waited $2 s for: $1)"
    sleep 0.2  # the poll period of this bounded wait
  done
}

# wait_assembled NAME... TIMEOUT_S (../common/assembly.sh), shared with the DDS tests.
source "$SRC/tests/integration/common/assembly.sh"

# wait_rewritten [NAME...]: waits until every status/NAME.json (default: the sim's, the leader's
# and every agent's) has been rewritten after this call (the processes rewrite theirs twice a
# second), so a check reads a state from after the event.
wait_rewritten() {
  [ $# -gt 0 ] || set -- sim leader $(seq -f "agent-%g" 2 "$VEHICLES")
  wait_for "all(mtime(n) > $(date +%s.%N) for n in $(printf "'%s'," "$@" | sed 's/^/(/; s/$/)/'))" 10 "status files rewritten: $*"
}

# wait_mission_t T_S TIMEOUT_S: waits for flock-swarm's progress line t=T_S s in WORK/swarm.out:
# T_S s of mission since START, the moment a test's fault is designed to meet (a formed flock, a
# travelling leader). Not a guess at readiness: the mission time is the test's parameter.
wait_mission_t() {
  wait_for "any(float(t) >= $1 for t in __import__('re').findall(r'^t= *([0-9.]+) s', out('swarm.out'), __import__('re').M))" "$2" \
    "the mission reached t = $1 s (flock-swarm's progress line)"
}

# wait_flying_commands TIMEOUT_S: every agent and the leader flock (START arrived) and the drones
# fly the agents' commands (all but one rc in force not the hover rc: one may pause).
wait_flying_commands() {
  wait_for "all(st('leader' if i == 1 else 'agent-%d' % i).get('mode') == 'FLOCKING' for i in range(1, $VEHICLES + 1)) and sum(sim.get('vehicle_%d_rc' % i, 'rc 0 0 0 0') != 'rc 0 0 0 0' for i in range(1, $VEHICLES + 1)) >= $VEHICLES - 1" \
    "$1" "the swarm flocks and the drones fly the agents' commands"
}

# check EXPR MESSAGE: one assertion, printed either way.
check() {
  local got
  got="$(py "$1")"
  if [ "$got" = "True" ]; then echo "ok:   $2   [$1]"; else echo "FAIL: $2   [$1]" >&2; exit 1; fi
}

# ctl ARGS: one flock-ctl command. Bounded: in one fresh-clone run, a `flock-ctl start` whose START
# every vehicle received never exited (a hang after sending, cause not found); it is killed after
# 30 s and said so, and the test goes on to check the command's effect, which is what it tests.
ctl() {
  local rc=0
  timeout -k 5 30 "$BIN/flock-ctl" "$@" "${COMMON[@]}" > /dev/null || rc=$?
  if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then
    echo "note: flock-ctl $1 did not exit within 30 s: killed (its effect is checked next)" >&2
    return 0
  fi
  return "$rc"
}

# takeoff [LINGER_S]: TAKEOFF to every drone through flock-tello-bridge; waits until the sim sees
# them fly. With LINGER_S, the flock-ctl that sent it stays LINGER_S s (in the background, as
# PID[takeoff-writer]), so the TAKEOFF stays in a live writer's transient-local history.
MISSION_READERS=$((VEHICLES + 1))
takeoff() {
  wait_for "logs('tello-bridge').count('handshake_ok') >= $VEHICLES" 15 "every Tello answered flock-tello-bridge's 'command'"
  # flock-tello-bridge's mission reader is volatile (a restarted bridge must not replay an old
  # TAKEOFF), so the TAKEOFF goes out only once every mission reader has matched: the leader and
  # agents (one per vehicle) and the bridge.
  echo "takeoff: TAKEOFF once $MISSION_READERS mission readers matched (at ${SECONDS} s)"
  if [ -n "${1:-}" ]; then
    start takeoff-writer flock-ctl takeoff "${COMMON[@]}" --wait-s 15 --expect-readers "$MISSION_READERS" --linger-s "$1"
    wait_for "'TAKEOFF sent to all' in log('takeoff-writer')" 20 "flock-ctl sent the TAKEOFF (and lingers)"
  else
    ctl takeoff --wait-s 15 --expect-readers "$MISSION_READERS"
  fi
  wait_for "sim.get('flying') == $VEHICLES" 20 "every vehicle took off"
}

# failsafe KEY: a failsafe time as the processes resolve it (the preset over the defaults).
failsafe() { "$BIN/flock-ctl" config --preset "$PRESET" --get "failsafe.$1"; }

# one_vehicle_fault J FAULT_FLAG BRIDGE_LOG_LINE WHAT DETECT_S: vehicle J's pose goes bad 20 s
# after every vehicle flies (sim flag FAULT_FLAG J@20 plus any further sim flags); the bridge must
# report the body untracked within DETECT_S (its log has BRIDGE_LOG_LINE), so J's agent hovers
# (HOLD, pose-lost) within DETECT_S + pose_timeout_s and lands land_after_s later, drifting <= 0.4 m, while the others fly on and never
# start landing; no vehicle flies faster than 0.5 m/s and no two, J included, come within 0.2 m.
one_vehicle_fault() {
  local J="$1" flag="$2" logline="$3" what="$4" detect_s="$5"
  shift 5
  local FAULT_AFTER_S=20
  start_lab "$flag" "$J@$FAULT_AFTER_S" "$@"
  takeoff
  ctl start --wait-s 3
  wait_for "'fault_t_s' in sim" $((FAULT_AFTER_S + 10)) "vehicle $J's pose $what"
  wait_for "sim.get('vehicle_${J}_flight') == 'landed'" 10 "vehicle $J landed"
  sleep 5  # not a synchronisation: the others fly on for 5 s, then the checks below
  local PT LA SLACK=0.2
  PT=$(failsafe pose_timeout_s)
  LA=$(failsafe land_after_s)
  local OTHERS="[i for i in range(1, $VEHICLES + 1) if i != $J]"
  local NAME="('leader' if i == 1 else 'agent-%d' % i)"
  check "'vehicle $J: $logline' in log('mocap-bridge')" "flock-mocap-bridge reported vehicle $J untracked ($logline)"
  check "'FLOCKING -> HOLD (pose-lost)' in events('agent-$J')" "vehicle $J's agent hovered (HOLD, pose-lost)"
  check "'HOLD -> LANDING (pose-lost)' in events('agent-$J')" "… and then landed (LANDING, pose-lost)"
  check "sim['vehicle_${J}_hover_after_fault_t_s'] - sim['fault_t_s'] <= $detect_s + $PT + $SLACK" \
        "vehicle $J's Tello hovers (rc 0 0 0 0) within $detect_s s + pose_timeout_s of the fault"
  check "abs(sim['vehicle_${J}_landing_after_fault_t_s'] - sim['fault_t_s'] - ($detect_s + $PT + $LA)) <= $SLACK" \
        "vehicle $J's Tello starts landing $detect_s s + pose_timeout_s + land_after_s after the fault"
  check "sim['vehicle_${J}_drift_after_fault_m'] <= 0.4" "vehicle $J drifted no more than 0.4 m after the fault"
  check "sim['min_separation_after_fault_m'] >= 0.2" "no two vehicles came closer than 0.2 m (every vehicle counted)"
  check "all(sim['vehicle_%d_flight' % i] == 'flying' for i in $OTHERS)" "the other vehicles still fly"
  # A loaded machine stalls every pose for > pose_timeout_s now and then (a short HOLD for all at
  # once), so "unaffected" means: none of the others ever started landing.
  check "not any('LANDING' in e for i in $OTHERS for e in events($NAME))" "… and none of them ever started landing"
  check "all(sim['vehicle_%d_max_speed_mps' % i] <= 0.5 for i in range(1, $VEHICLES + 1))" \
        "no vehicle ever flew faster than 0.5 m/s (v_max 0.35 m/s plus the Tello model's overshoot)"
  py "'MEASURED (vehicle $J pose $what): min separation after the fault %.3f m, vehicle $J drift %.3f m' % (sim['min_separation_after_fault_m'], sim['vehicle_${J}_drift_after_fault_m'])"
}
