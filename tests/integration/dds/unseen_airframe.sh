#!/usr/bin/env bash
# An airframe whose pose is published but whose state is never heard (its process never came up,
# or, with DDS-Security, the two never authenticated) is an obstacle at its pose: to the followers
# in their cliques, to the leader as a passive airframe its closing speed is limited toward. Here
# `flock-ctl inject --kind airframe` publishes id 9's pose, hovering 1.2 m ahead of the leader
# on its path, with no state; nobody may come within 2 r_coll = 0.24 m of it (checked from the
# sim's own poses). Without the rule the leader flies through it.
source "$(dirname "$0")/lib.sh"
DOM=$((149 + DOMAIN_SHIFT))
P=(--domain "$DOM" --swarm it-unseen)
"$BIN/flock-ctl" echo pose "${P[@]}" --duration 150 > "$WORK/pose.txt" 2> "$WORK/echo.err" &
PIDS+=($!)
ECHO=$!
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 45 --out "$WORK/run" "${P[@]}" --no-plot \
  > "$WORK/swarm.out" 2>&1 &
PIDS+=($!)
SWARM=$!
wait_mission_t 15 120
# Where the leader is going: its latest state, and a point 1.2 m ahead along its velocity.
"$BIN/flock-ctl" echo state "${P[@]}" --count 40 --duration 5 > "$WORK/state.txt" 2>&1 || true
AT=$(python3 - "$WORK/state.txt" <<'PY'
import math, re, sys
last = None
for line in open(sys.argv[1]):
    m = re.match(r"state id 1 \S+ \S+ stamp -?\d+ p \(([^)]*)\) v \(([^)]*)\)", line)
    if m: last = ([float(x) for x in m.group(1).split(",")], [float(x) for x in m.group(2).split(",")])
assert last, "no state of the leader"
p, v = last
speed = math.hypot(v[0], v[1])
assert speed > 0.05, f"the leader is not travelling ({speed:.3f} m/s)"
print(f"{p[0] + 1.2 * v[0] / speed:.3f},{p[1] + 1.2 * v[1] / speed:.3f},{p[2]:.3f}")
PY
) || fail "could not place the airframe ahead of the leader: $AT"
echo "ok:   airframe 9 placed at $AT, 1.2 m ahead of the travelling leader"
T0=$(date +%s.%N)
"$BIN/flock-ctl" inject --topic pose --kind airframe --id 9 --at "$AT" --count 300 --rate-hz 20 "${P[@]}" \
  > "$WORK/inject.txt" 2>&1 || fail "inject failed: $(cat "$WORK/inject.txt")"
T1=$(date +%s.%N)
wait "$SWARM" || fail "flock-swarm exited $?"
kill "$ECHO" 2>/dev/null || true
wait "$ECHO" 2>/dev/null || true
check 'sup["unexpected_exits"] == 0 and s["unsafe_steps"] == 0' "no process died, no unsafe step among the vehicles"
check 'all("running" in log(n) for n in ["leader", "agent-2"])' "the swarm ran"
check 'min(math.dist(q["p"], tuple(map(float, "'"$AT"'".split(",")))) for q in echoed("pose.txt") if q["id"] in range(1, 6) and '"$T0"' <= q["stamp_s"] <= '"$T1"') >= 0.24' \
  "every vehicle kept >= 0.24 m from the airframe it only had a pose of (sim poses, while it was published)"
check 'sum(1 for q in echoed("pose.txt") if q["id"] == 9) >= 250' "the airframe's poses were on the wire"
