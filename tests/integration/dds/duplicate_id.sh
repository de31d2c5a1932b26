#!/usr/bin/env bash
# A second agent started with an id already in use refuses to run, with a clear message.
source "$(dirname "$0")/lib.sh"
D=(--domain $((107 + DOMAIN_SHIFT)) --swarm it-dup)
"$BIN/flock-sim" --vehicles 3 "${D[@]}" > "$WORK/sim.log" 2>&1 & PIDS+=($!)
"$BIN/flock-agent" --id 2 "${D[@]}" > "$WORK/first.log" 2>&1 & PIDS+=($!)
FIRST=$!
# Wait until the first agent publishes vehicle 2's state (it does once it has its pose).
"$BIN/flock-ctl" echo state --count 1 --duration 20 "${D[@]}" > "$WORK/first-state.txt" 2>&1 || true
grep -q "state id 2 " "$WORK/first-state.txt" || fail "the first agent published no state in 20 s"
set +e
timeout 20 "$BIN/flock-agent" --id 2 "${D[@]}" > "$WORK/second.log" 2>&1
RC=$?
set -e
cat "$WORK/second.log"
[ "$RC" -eq 3 ] || fail "second agent exit code $RC, expected 3 (duplicate id)"
grep -q "refusing to run a second one" "$WORK/second.log" || fail "no clear message"
kill -0 "$FIRST" 2>/dev/null || fail "the first agent died"
echo "ok:   the second agent refused to run; the first one is unharmed"
