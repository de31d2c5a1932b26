#!/usr/bin/env bash
# Injected bad samples (NaN, out of range, bad id, duplicate id) are rejected, counted and logged
# once, and the flight goes on unharmed.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 22 --out "$WORK/run" --domain $((106 + DOMAIN_SHIFT)) \
  --swarm it-bad --no-plot --log-level info > "$WORK/swarm.out" 2>&1 &
PIDS+=($!)
SWARM=$!
for _ in $(seq 100); do grep -q "START" "$WORK/swarm.out" 2>/dev/null && break; sleep 0.2; done
sleep 6
C=("$BIN/flock-ctl" inject --domain $((106 + DOMAIN_SHIFT)) --swarm it-bad --count 5 --rate-hz 20)
"${C[@]}" --topic pose --kind nan --id 3
"${C[@]}" --topic pose --kind range --id 2
"${C[@]}" --topic state --kind nan --id 4
"${C[@]}" --topic state --kind bad-id --id 4
"${C[@]}" --topic state --kind duplicate-id --id 5
wait "$SWARM" || fail "flock-swarm exited $?"
check "st('agent-3')['rejected_not-finite'] >= 1" "agent 3 rejected the NaN poses"
check "st('agent-2')['rejected_out-of-range'] >= 1" "agent 2 rejected the out-of-range poses"
check "all(st('agent-%d' % i)['rejected_not-finite'] >= 1 for i in (2,4,5))" "agents rejected the NaN states"
check "all(st('agent-%d' % i)['rejected_bad-id'] >= 1 for i in (2,3,4,5))" "agents rejected the bad-id states"
check "st('agent-5')['rejected_duplicate-id'] >= 1 and all(st('agent-%d' % i)['rejected_duplicate-id'] >= 1 for i in (2,3,4))" "the duplicate id was rejected"
check "log('agent-3').count('rejected pose sample (id 3): not-finite') == 1" "logged once, counted after"
check "s['samples_rejected'] >= 5" "the summary counts the rejections"
check "all(r['px_m'] not in ('nan', '-nan') for r in rows())" "no NaN reached the flight"
check "s['unsafe_steps'] == 0 and all(st('agent-%d' % i)['mode'] == 'FLOCKING' for i in (2,3,4,5))" "the flight went on"
