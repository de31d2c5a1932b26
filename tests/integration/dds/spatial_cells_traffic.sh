#!/usr/bin/env bash
# Spatial partitions cut what an agent receives (docs/swarm.md "Spatial partitions"): 7 vehicles
# spread over a 12 m start box with 2 m cells. With cells off every agent receives every
# vehicle's state, 7 / Δt = 140 samples/s (paper-tuned Δt = 0.05 s; system_bench measured 139.9);
# with 2 m cells an agent reads only the vehicles in the 3 x 3 block (6 m x 6 m) around it and
# the leader, so the median agent must receive well under that while the vehicles are spread
# (read 5 s into the mission, before the flock has gathered), and no agent more than all of it.
# Poses: each agent gets its own at the sim's full rate (1/Δt = 20 Hz) through its pose partition,
# and the others' airframes as copies at 10 Hz (kAirframePosePeriodS = 0.1 s) from the block, so at
# most 20 + 7 × 10 = 90 poses/s (its own copy included); the swarm's partition, which the tools read,
# still carries every pose: flock-ctl echo counts 7 × 20 = 140/s there.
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
check "all(st('agent-%d' % i)['own_pose_rx_per_s'] >= 18 for i in range(2, $N + 1))" "every agent gets its own pose at the full 20 Hz"
check "all(st('agent-%d' % i)['pose_rx_per_s'] - st('agent-%d' % i)['own_pose_rx_per_s'] <= 1.1 * $N * 10 for i in range(2, $N + 1))" \
  "the others' poses come as 10 Hz airframe copies (at most 1.1 x $N x 10/s)"
"$BIN/flock-ctl" --domain $((122 + DOMAIN_SHIFT)) --swarm it-cells-traffic --log-level warn echo pose --duration 3 \
  > "$WORK/echo.out" 2>&1 || fail "flock-ctl echo pose failed: $(tail -3 "$WORK/echo.out")"
check "len([l for l in out('echo.out').splitlines() if l.startswith('pose id')]) >= 0.8 * 2 * $ALL" \
  "the swarm partition carries every pose at the full rate (flock-ctl echo for 3 s, 1 s of it discovery: >= 80 % of 2 s x $ALL/s)"
value "'MEASURED: poses/s per agent (own) %s' % [(round(st('agent-%d' % i)['pose_rx_per_s']), round(st('agent-%d' % i)['own_pose_rx_per_s'])) for i in range(2, $N + 1)]"
value "'MEASURED: flock-ctl echo pose lines in 3 s: %d' % len([l for l in out('echo.out').splitlines() if l.startswith('pose id')])"
value "'MEASURED: state samples/s per agent %s of %d with cells off' % ([round(r) for r in $RATES], $ALL)"
wait $SWARM || fail "flock-swarm exited $?"
check 's["vehicles"] == '$N "the monitor (swarm partition) still observed all $N vehicles"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 'sup["unexpected_exits"] == 0' "no process died"
