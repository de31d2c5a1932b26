#!/usr/bin/env bash
# Issue 9, item 1: an operator whose clock runs 60 s ahead sends START to a flocking 5-vehicle
# swarm; once every agent has refused it, a normal operator sends EMERGENCY_STOP. Every vehicle
# stops (agents, leader and sim), the future-stamped START is refused with a warning naming its
# sender, and flock-ctl reports every vehicle in EMERGENCY. (Before: the START's stamp shadowed the e-stop, 0 of 5.)
source "$(dirname "$0")/lib.sh"
D=(--domain $((108 + DOMAIN_SHIFT)) --swarm it-skew)
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 20 --out "$WORK/run" "${D[@]}" \
  --no-plot --log-level info > "$WORK/swarm.out" 2>&1 &
PIDS+=($!)
SWARM=$!
wait_for "'START' in out('swarm.out')" 40 "flock-swarm saw every vehicle and sent START"
wait_flocking leader agent-2 agent-3 agent-4 agent-5 15
wait_mission_t 6 30  # a swarm flocking for 6 s
# The skewed operator: its exit code is not the point (its START is refused).
"$BIN/flock-ctl" start "${D[@]}" --stamp-offset-s 60 --expect-readers 6 --wait-s 5 --result-wait-s 1 \
  > "$WORK/ctl-skewed.out" 2>&1 || true
# The e-stop follows the skewed START once every agent has received (and refused) it.
wait_for "all('s in the future' in log('agent-%d' % i) for i in (2, 3, 4, 5))" 10 "every agent received the future-stamped START"
"$BIN/flock-ctl" estop "${D[@]}" --expect-readers 6 --wait-s 5 --expect-vehicles 5 > "$WORK/ctl.out" 2>&1 \
  || fail "flock-ctl estop did not report every vehicle stopped: $(cat "$WORK/ctl.out")"
cat "$WORK/ctl-skewed.out" "$WORK/ctl.out"
grep -q "5 of 5 vehicle(s) show EMERGENCY_STOP" "$WORK/ctl.out" || fail "flock-ctl did not report 5 of 5"
wait "$SWARM" || fail "flock-swarm exited $?"
check "st('leader')['mode'] == 'EMERGENCY'" "the leader is in EMERGENCY"
for i in 2 3 4 5; do
  check "st('agent-$i')['mode'] == 'EMERGENCY'" "agent $i is in EMERGENCY"
  check "'s in the future' in log('agent-$i') and 'refused' in log('agent-$i') and 'from writer' in log('agent-$i')" \
        "agent $i refused the future-stamped START with a warning naming the writer"
done
check "st('sim')['landed'] == 5 and all(st('sim')['vehicle_%d_motors_off' % i] == 1 for i in range(1, 6))" \
      "every motor is off"
