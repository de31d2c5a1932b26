#!/usr/bin/env bash
# Killing the leader makes the followers hold (within the leader timeout); restarting it resumes
# the flight (followers back in FLOCKING), and nobody collides meanwhile.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration 40 --out "$WORK/run" --domain $((103 + DOMAIN_SHIFT)) \
  --swarm it-leader --no-plot --log-level info --fault 15:kill:1 --fault 18:restart:1 > "$WORK/swarm.out" 2>&1 \
  || fail "flock-swarm exited $?"
check 'any(c["name"] == "leader" and c["starts"] == 2 for c in sup["children"])' "leader killed and restarted"
check 'sup["unexpected_exits"] == 0' "no process died unexpectedly"
for i in 2 3 4 5 6 7; do
  check "'FLOCKING -> HOLD (leader-lost)' in events('agent-$i')" "agent $i held when the leader died"
  # The first leader-lost hold after the kill (a leader reporting HOLD (pose-lost) under load also
  # counts as lost, so later short holds may follow).
  check "min(e['t_s'] for e in st('agent-$i')['events'] if e['text'].endswith('HOLD (leader-lost)') and e['t_s'] > sup['start_wall_s'] + 15) - (sup['start_wall_s'] + 15) <= fs['leader_timeout_s'] + 0.6" \
        "agent $i held within leader_timeout_s (+0.6 s for the liveliness/step granularity)"
  check "events('agent-$i').index('FLOCKING -> HOLD (leader-lost)') < len(events('agent-$i')) - 1 and events('agent-$i')[-1] == 'HOLD -> FLOCKING (none)'" \
        "agent $i resumed flocking after the restart"
  check "st('agent-$i')['mode'] == 'FLOCKING'" "agent $i flocks at the end"
done
check 's["d_min_m"] >= 0.24 and s["unsafe_steps"] == 0' "safe throughout"
