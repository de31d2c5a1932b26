#!/usr/bin/env bash
# Spatial partitions with small cells (docs/swarm.md "Spatial partitions"): 3 m cells, hysteresis
# 0.25 m (guaranteed radius 2.5 m, the agents' sensing radius cap), while the leader's path crosses
# several cell borders. Every agent changes cell at least once; no agent ever loses a vehicle
# within its sensing radius while it flocks (neighbours_lost_within_sensing, read while the swarm
# still flies: the shutdown that stops the sim first is no loss); and the flock forms as with one
# partition. (With 2 m cells, a 1.5 m sensing radius, paper-tuned's flock formed in 16-22 s in
# two runs and not within 50 s in a third: the cap, not the partitions, spreads it.)
source "$(dirname "$0")/lib.sh"
N=7
"$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 70 --out "$WORK/run" --domain $((121 + DOMAIN_SHIFT)) \
  --swarm it-cells --no-plot --log-level info --set dds.cell_size_m=3 --set dds.cell_hysteresis_m=0.25 \
  > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
wait_mission_t 66 140
AGENTS="range(2, $N + 1)"
check "all(st('agent-%d' % i)['spatial_partitions'] == 1 and st('agent-%d' % i)['sensing_radius_m'] == 2.5 for i in $AGENTS)" \
      "every agent reads its 3 x 3 block, sensing radius capped at 3 - 2 x 0.25 = 2.5 m"
check "all(st('agent-%d' % i)['cell_changes'] >= 1 for i in $AGENTS)" "every agent changed cell at least once"
check "st('leader')['cell_changes'] >= 1" "the leader changed cell too"
check "all(st('agent-%d' % i)['neighbours_lost_within_sensing'] == 0 for i in $AGENTS)" \
      "no agent lost a vehicle within its sensing radius"
check "all(st('agent-%d' % i)['mode'] == 'FLOCKING' for i in $AGENTS)" "every agent still flocks"
check "st('sim')['pose_cell_changes'] >= $N" "the sim moved the pose writers from cell to cell"
value "'MEASURED: cell changes per agent %s, forgotten %s, state samples/s %s' % ([st('agent-%d' % i)['cell_changes'] for i in $AGENTS], [st('agent-%d' % i)['neighbours_forgotten'] for i in $AGENTS], [round(st('agent-%d' % i)['state_rx_per_s']) for i in $AGENTS])"
wait $SWARM || fail "flock-swarm exited $?"
check 's["formation_time_s"] is not None' "the flock forms"
check 's["order_mean"] >= 0.95' "order after formation >= 0.95"
check 's["d_min_m"] >= 0.24' "d_min >= 0.24 m"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["vehicles"] == '$N "all $N vehicles observed by the monitor (it reads the swarm partition)"
check 'sup["unexpected_exits"] == 0' "no process died"
