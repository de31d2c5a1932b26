#!/usr/bin/env bash
# A 16-vehicle swarm: every vehicle is up, gets its own pose and hears every other vehicle.
# Fast DDS keeps 10 instances per reader and writer unless told otherwise, and every keyed topic
# has one instance per vehicle id: with the default, vehicles 11.. never got a pose (the sim's pose
# writer refused their instances), the monitor heard 10 states, and flock-swarm started after its
# start-up timeout with 10 of 16 vehicles (config/dds/flock_profiles.xml now allows 256).
source "$(dirname "$0")/lib.sh"
N=16
"$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 12 --out "$WORK/run" --domain $((119 + DOMAIN_SHIFT)) \
  --swarm it-beyond-ten --no-plot --log-level warn --start-timeout-s 30 > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
check 's["discovery_s"] is not None' "every one of the $N vehicles was up before START (no start-up timeout)"
check 's["vehicles"] == '$N "all $N vehicles observed by the monitor"
check "all(st('agent-%d' % i)['pose_rx_delay_us_samples'] > 0 for i in range(2, $N + 1))" "every agent got its own pose (ids 11..$N too)"
check "all(st('sim')['vehicle_%d_commands' % i] > 0 for i in range(1, $N + 1))" "the sim got velocity commands of every vehicle"
check 's["unsafe_steps"] == 0' "no unsafe step"
value "'MEASURED (16 vehicles): discovery %.1f s, others alive per agent at the end min %d' % (s['discovery_s'], min(st('agent-%d' % i)['others_alive'] for i in range(2, $N + 1)))"
