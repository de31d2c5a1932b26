#!/usr/bin/env bash
# Spatial partitions cut what an agent receives (docs/swarm.md "Spatial partitions"): 7 vehicles
# spread over a 12 m start box with 2 m cells. With cells off every agent receives every
# vehicle's state, 7 / Δt = 140 samples/s (paper-tuned Δt = 0.05 s; system_bench measured 139.9);
# with 2 m cells an agent reads only the vehicles in the 3 x 3 block (6 m x 6 m) around it and
# the leader, so the median agent must receive well under that while the vehicles are spread
# (read 5 s into the mission, before the flock has gathered), and no agent more than all of it.
source "$(dirname "$0")/lib.sh"
N=7
"$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 15 --out "$WORK/run" --domain $((122 + DOMAIN_SHIFT)) \
  --swarm it-cells-traffic --no-plot --log-level warn --set dds.cell_size_m=2 \
  --set scenario.init_box_m=12 --set scenario.init_box_scaling=fixed > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
wait_mission_t 5 90
wait_rewritten $(for i in $(seq 2 $N); do printf 'agent-%d ' $i; done)
ALL=$((N * 20))
RATES="sorted(st('agent-%d' % i)['state_rx_per_s'] for i in range(2, $N + 1))"
check "$RATES[($N - 1) // 2] < 0.8 * $ALL" "the median agent receives under 80 % of the $ALL states/s every vehicle sends"
check "$RATES[-1] <= 1.05 * $ALL" "no agent receives more than every vehicle's states"
check "all(st('agent-%d' % i)['pose_rx_per_s'] < 1.05 * $ALL for i in range(2, $N + 1))" "… nor more than every pose"
value "'MEASURED: state samples/s per agent %s of %d with cells off' % ([round(r) for r in $RATES], $ALL)"
wait $SWARM || fail "flock-swarm exited $?"
check 's["vehicles"] == '$N "the monitor (swarm partition) still observed all $N vehicles"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 'sup["unexpected_exits"] == 0' "no process died"
