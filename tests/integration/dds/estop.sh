#!/usr/bin/env bash
# An EMERGENCY_STOP from flock-ctl reaches every vehicle within 100 ms: every agent and the leader
# go to EMERGENCY, the sim switches every motor off.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration 22 --out "$WORK/run" --domain $((105 + DOMAIN_SHIFT)) \
  --swarm it-estop --no-plot --log-level info > "$WORK/swarm.out" 2>&1 &
PIDS+=($!)
SWARM=$!
wait_for "'START' in out('swarm.out')" 40 "flock-swarm saw every vehicle and sent START"
# The stop must meet a flying swarm: every agent and the leader flocking (their status files).
wait_flocking leader agent-2 agent-3 agent-4 agent-5 agent-6 agent-7 15
wait_mission_t 10 30  # … after 10 s of flight
"$BIN/flock-ctl" estop --domain $((105 + DOMAIN_SHIFT)) --swarm it-estop --expect-readers 8 --wait-s 5 > "$WORK/ctl.out" 2>&1 \
  || fail "flock-ctl estop failed: $(cat "$WORK/ctl.out")"
wait "$SWARM" || fail "flock-swarm exited $?"
cat "$WORK/ctl.out"
check "st('leader')['estop_latency_ms'] <= 100 and st('leader')['mode'] == 'EMERGENCY'" "the leader stopped within 100 ms"
for i in 2 3 4 5 6 7; do
  check "0 <= st('agent-$i')['estop_latency_ms'] <= 100 and st('agent-$i')['mode'] == 'EMERGENCY'" "agent $i stopped within 100 ms"
done
check "0 <= st('sim')['estop_latency_ms_max'] <= 100" "the sim stopped within 100 ms"
check "st('sim')['landed'] == 7 and all(st('sim')['vehicle_%d_motors_off' % i] == 1 for i in range(1, 8))" "every motor is off"
check 's["unsafe_steps"] == 0 and min(pair_distances()) >= 0.24' "every vehicle >= 0.24 m apart, before and after the stop"
