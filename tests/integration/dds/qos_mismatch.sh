#!/usr/bin/env bash
# Two nodes with different presets (paper-tuned: Δt 0.05 s, state deadline 0.15 s; experiment:
# Δt 0.02 s, deadline 0.06 s) cannot match on 'state': the agent's reader asks for a shorter
# deadline than the leader's writer offers. Both sides must report it as an error naming the
# topic and the policy, not drop each other silently.
source "$(dirname "$0")/lib.sh"
D=(--domain $((117 + DOMAIN_SHIFT)) --swarm it-qos)
"$BIN/flock-leader" "${D[@]}" --preset paper-tuned --id-check-s 0 > "$WORK/leader.log" 2>&1 & PIDS+=($!)
"$BIN/flock-agent" --id 2 "${D[@]}" --preset experiment --id-check-s 0 > "$WORK/agent.log" 2>&1 & PIDS+=($!)
for _ in $(seq 1 300); do
  if grep -q "incompatible QoS on topic 'state': this reader .* policy DEADLINE" "$WORK/agent.log" &&
     grep -q "incompatible QoS on topic 'state': this writer .* policy DEADLINE" "$WORK/leader.log"; then
    break
  fi
  sleep 0.1
done
echo "--- agent"; grep -i "incompatible" "$WORK/agent.log" || true
echo "--- leader"; grep -i "incompatible" "$WORK/leader.log" || true
grep -q "\[error\].*incompatible QoS on topic 'state': this reader .* policy DEADLINE" "$WORK/agent.log" ||
  fail "the agent (experiment preset) did not report the incompatible state deadline"
grep -q "\[error\].*incompatible QoS on topic 'state': this writer .* policy DEADLINE" "$WORK/leader.log" ||
  fail "the leader (paper-tuned preset) did not report the incompatible state deadline"
echo "ok:   both sides of the preset mismatch logged an error naming topic 'state' and policy DEADLINE"
