#!/usr/bin/env bash
# A pose source that does not publish in the spatial partitions (docs/swarm.md "Spatial
# partitions"): another vendor's mocap node, or any writer of `pose` in the swarm partition alone.
# Here flock-sim runs with spatial partitions off (one pose writer in '<swarm>' only, as such a
# source would), while the leader and the agents run the default (cells on). Each vehicle reads
# '<swarm>' until discovery shows that its own pose's writer publishes in the cells, which this one
# never does: so it keeps reading the swarm partition (log and status say so), never loses its
# pose, and flies. The flock forms as usual and nothing is unsafe. (A vehicle that moved to its
# cells regardless lost its pose for good and landed before START.)
source "$(dirname "$0")/lib.sh"
N=5
COMMON=(--domain $((123 + DOMAIN_SHIFT)) --swarm it-foreign --preset paper-tuned --log-level info)
mkdir -p "$WORK/run/status" "$WORK/run/logs"
start() {  # start NAME BINARY ARGS...
  local name=$1 bin=$2
  shift 2
  "$BIN/$bin" "$@" "${COMMON[@]}" --status-file "$WORK/run/status/$name.json" > "$WORK/run/logs/$name.log" 2>&1 &
  PIDS+=($!)
}
start sim flock-sim --vehicles $N --set dds.cell_size_m=0
start leader flock-leader
for i in $(seq 2 $N); do start "agent-$i" flock-agent --id "$i"; done
"$BIN/flock-swarm" --attach --vehicles $N --duration 35 --start-timeout-s 30 --out "$WORK/run" --no-plot "${COMMON[@]}" \
  > "$WORK/swarm.out" 2>&1 &
MON=$!
PIDS+=($MON)
NAMES="['leader'] + ['agent-%d' % i for i in range(2, $N + 1)]"
wait_mission_t 30 90
check "all(st(n)['spatial_partitions'] == 1 and st(n)['reads_whole_swarm'] == 1 for n in $NAMES)" \
      "every vehicle (cells on) keeps reading the swarm partition"
check "all('reading the whole swarm partition' in log(n) for n in $NAMES)" "… and logged why"
check "not any('pose-lost' in e for n in $NAMES for e in events(n))" "no vehicle ever lost its pose"
check "all(st(n)['mode'] == 'FLOCKING' for n in $NAMES)" "every vehicle flocks on the foreign source's poses"
wait $MON || fail "flock-swarm --attach exited $?"
check 's["vehicles"] == '$N "the monitor saw all $N vehicles"
check 's["formation_time_s"] is not None and s["order_mean"] >= 0.95' "the flock forms (order >= 0.95 after formation)"
check 's["d_min_m"] >= 0.24 and s["unsafe_steps"] == 0' "safe throughout (d_min >= 0.24 m, no unsafe step)"
