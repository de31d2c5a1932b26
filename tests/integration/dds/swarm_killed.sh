#!/usr/bin/env bash
# SIGKILL of flock-swarm mid-run (issue 9, item 9): timeseries.csv already holds every second up to
# the kill, for every vehicle (rows are flushed before each progress line "t= N s" is printed), and
# every process it started stops with it (SIGTERM on the parent's death) instead of flying on.
source "$(dirname "$0")/lib.sh"
D=$((114 + DOMAIN_SHIFT))
N=5
"$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 60 --out "$WORK/run" --domain $D \
  --swarm it-killed --no-plot --log-level info > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
KILL_AT_S=8
for _ in $(seq 300); do grep -q "^t= *$KILL_AT_S.0 s" "$WORK/swarm.out" 2>/dev/null && break; sleep 0.1; done
grep -q "^t= *$KILL_AT_S.0 s" "$WORK/swarm.out" || fail "no progress line t=$KILL_AT_S.0 s: $(tail -5 "$WORK/swarm.out")"
# The processes flock-swarm started (their parent is flock-swarm), then the kill.
children() {
  python3 - "$1" <<'PY'
import os, sys
parent = sys.argv[1]
for p in os.listdir("/proc"):
    if not p.isdigit(): continue
    try: stat = open(f"/proc/{p}/stat").read()
    except OSError: continue
    rest = stat.rsplit(")", 1)[1].split()
    if rest[1] == parent: print(p)
PY
}
KIDS=$(children $SWARM)
kill -KILL $SWARM
wait $SWARM 2>/dev/null || true
[ "$(echo "$KIDS" | wc -w)" -eq $((N + 1)) ] || fail "expected sim + $N vehicles under flock-swarm, saw: $KIDS"
echo "$KIDS" | tr ' ' '\n' > "$WORK/children.txt"

python3 - "$WORK/run/timeseries.csv" $KILL_AT_S $N <<'PY' || fail "timeseries.csv does not hold every second up to the kill"
import collections, csv, sys
path, kill_at, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
frames = collections.defaultdict(set)      # second -> distinct sample times
ids = collections.defaultdict(set)         # second -> vehicle ids
with open(path) as f:
    for r in csv.DictReader(f):
        k = int(float(r["t_s"]))
        frames[k].add(r["t_s"])
        ids[k].add(int(r["id"]))
ok = True
for k in range(kill_at):
    good = len(frames[k]) >= 5 and ids[k] == set(range(1, n + 1))
    ok &= good
    print(("ok:   " if good else "FAIL: ") + f"second {k}: {len(frames[k])} samples, vehicles {sorted(ids[k])}")
sys.exit(0 if ok else 1)
PY
echo "ok:   timeseries.csv holds every second 0..$((KILL_AT_S - 1)) for all $N vehicles"
# Every started process, each vehicle's included, ends within 5 s of the supervisor's death.
alive() {
  local n=0
  for p in $KIDS; do
    if [ -r "/proc/$p/stat" ] && [ "$(awk '{print $3}' "/proc/$p/stat" 2>/dev/null)" != "Z" ]; then n=$((n + 1)); fi
  done
  echo $n
}
for _ in $(seq 50); do [ "$(alive)" -eq 0 ] && break; sleep 0.1; done
[ "$(alive)" -eq 0 ] || { for p in $KIDS; do kill -KILL "$p" 2>/dev/null || true; done; fail "$(alive) processes kept running after flock-swarm was killed"; }
echo "ok:   sim, leader and every agent stopped within 5 s of flock-swarm's SIGKILL"
