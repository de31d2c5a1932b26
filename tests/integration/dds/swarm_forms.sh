#!/usr/bin/env bash
# A 7-vehicle swarm (sim, leader, 6 agents as separate processes) forms and follows the S path:
# order >= 0.95 after formation, d_min >= 0.24 m (the paper's bound), no unsafe step.
# And no process logs an error line.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration 50 --out "$WORK/run" --domain $((101 + DOMAIN_SHIFT)) \
  --swarm it-forms --no-plot --log-level warn > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
check 's["formation_time_s"] is not None' "the flock forms"
check 's["order_mean"] >= 0.95' "order after formation >= 0.95"
check 's["d_min_m"] >= 0.24' "d_min >= 0.24 m"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["vehicles"] == 7' "all 7 vehicles observed"
check 'sup["unexpected_exits"] == 0' "no process died"
check 's["latency_samples"] > 0 and s["latency_us_p50"] > 0' "pose->command latency measured"
check 'max(float(r["t_s"]) for r in rows()) >= 45' "the run lasted its duration"
# A normal run logs no error: not the sim, the leader, an agent, nor flock-swarm and its monitor.
assert_no_error_lines "$WORK/run/logs" "$WORK/swarm.out"
