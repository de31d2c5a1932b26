#!/usr/bin/env bash
# Injected bad samples (NaN, out of range, bad id, duplicate id) are rejected, counted and logged
# once, and the flight goes on unharmed.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 22 --out "$WORK/run" --domain $((106 + DOMAIN_SHIFT)) \
  --swarm it-bad --no-plot --log-level info > "$WORK/swarm.out" 2>&1 &
PIDS+=($!)
SWARM=$!
wait_for "'START' in out('swarm.out')" 40 "flock-swarm saw every vehicle and sent START"
wait_flocking leader agent-2 agent-3 agent-4 agent-5 15
wait_mission_t 6 30  # the bad samples meet a flock in flight for 6 s
# The receivers' own output across the injections: every vehicle's state and velocity command as
# the agents and the leader publish them (the sim flies the commands), recorded from before the
# first injection until every vehicle has published again after the last one.
E=(--domain $((106 + DOMAIN_SHIFT)) --swarm it-bad --duration 60)
"$BIN/flock-ctl" echo state "${E[@]}" > "$WORK/state.txt" 2>&1 & PIDS+=($!); ECHO_STATE=$!
"$BIN/flock-ctl" echo velocity_command "${E[@]}" > "$WORK/command.txt" 2>&1 & PIDS+=($!); ECHO_COMMAND=$!
# heard_all S C: every vehicle's state in state.txt past byte S and its command in command.txt past byte C.
heard_all() { echo "all(('state id %d ' % i) in out('state.txt')[$1:] and ('command id %d ' % i) in out('command.txt')[$2:] for i in range(1, 6))"; }
wait_for "$(heard_all 0 0)" 15 "the echoes hear every vehicle's state and command"
C=("$BIN/flock-ctl" inject --domain $((106 + DOMAIN_SHIFT)) --swarm it-bad --count 5 --rate-hz 20)
"${C[@]}" --topic pose --kind nan --id 3
"${C[@]}" --topic pose --kind range --id 2
"${C[@]}" --topic state --kind nan --id 4
"${C[@]}" --topic state --kind bad-id --id 4
"${C[@]}" --topic state --kind duplicate-id --id 5
wait_for "$(heard_all "$(wc -c < "$WORK/state.txt")" "$(wc -c < "$WORK/command.txt")")" 10 \
  "every vehicle published its state and command again after the injections"
kill "$ECHO_STATE" "$ECHO_COMMAND"
wait "$ECHO_STATE" "$ECHO_COMMAND" || true
wait "$SWARM" || fail "flock-swarm exited $?"
check "st('agent-3')['rejected_not-finite'] >= 1" "agent 3 rejected the NaN poses"
check "st('agent-2')['rejected_out-of-range'] >= 1" "agent 2 rejected the out-of-range poses"
check "all(st('agent-%d' % i)['rejected_not-finite'] >= 1 for i in (2,4,5))" "agents rejected the NaN states"
check "all(st('agent-%d' % i)['rejected_bad-id'] >= 1 for i in (2,3,4,5))" "agents rejected the bad-id states"
check "st('agent-5')['rejected_duplicate-id'] >= 1 and all(st('agent-%d' % i)['rejected_duplicate-id'] >= 1 for i in (2,3,4))" "the duplicate id was rejected"
check "log('agent-3').count('rejected pose sample (id 3): not-finite') == 1" "logged once, counted after"
check "s['samples_rejected'] >= 5" "the summary counts the rejections"
# Nothing bad got through, from the receivers' own output (not the monitor's, which filters):
# agents 2 and 3 (no state was injected for them) published their own states from their true
# poses, not from the NaN or the 1e6 m one; every vehicle's command stayed finite and within
# v_max (paper-tuned 0.35 m/s, config/presets, +1 % for rounding); the sim, which flies the
# commands and validates them, rejected none.
check "len([q for q in echoed('state.txt') if q['id'] in (2, 3)]) >= 50" "the agents' states were recorded across the injections"
check "all(all(math.isfinite(c) and abs(c) < 100 for c in q['p'] + q['v']) for q in echoed('state.txt') if q['id'] in (2, 3))" \
      "agents 2 and 3 never published a state from a NaN or out-of-range pose"
check "len(commands('command.txt')) >= 50 and {c[0] for c in commands('command.txt')} == {1, 2, 3, 4, 5}" "every vehicle's commands were recorded across the injections"
check "all(all(math.isfinite(x) for x in c[2]) and math.hypot(*c[2]) <= 0.35 * 1.01 for c in commands('command.txt'))" \
      "every velocity command stayed finite and within v_max"
check "st('sim')['samples_rejected'] == 0" "the sim received no bad velocity command"
check "s['unsafe_steps'] == 0 and all(st('agent-%d' % i)['mode'] == 'FLOCKING' for i in (2,3,4,5))" "the flight went on"
