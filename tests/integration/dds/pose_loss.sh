#!/usr/bin/env bash
# Stopping one vehicle's pose stream makes it hover (HOLD, pose-lost) within pose_timeout_s and
# land land_after_s later (architecture.md, Failsafes); the sim sees it land; the others fly on.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 25 --out "$WORK/run" --domain $((104 + DOMAIN_SHIFT)) \
  --swarm it-pose --no-plot --log-level info --fault 12:drop-pose:3 > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
DT=0.05  # control period of paper-tuned; one step of granularity is allowed on each timing
check "'FLOCKING -> HOLD (pose-lost)' in events('agent-3')" "agent 3 hovered"
check "'HOLD -> LANDING (pose-lost)' in events('agent-3')" "agent 3 then landed"
check "st('agent-3')['pose_lost_hold_t_s'] - st('agent-3')['pose_lost_last_pose_t_s'] <= fs['pose_timeout_s'] + 1.5*$DT + 0.02" \
      "hover within pose_timeout_s of the last pose"
check "abs(st('agent-3')['pose_lost_landing_t_s'] - st('agent-3')['pose_lost_hold_t_s'] - fs['land_after_s']) <= 1.5*$DT + 0.02" \
      "landing land_after_s after the hover began"
check "st('agent-3')['mode'] in ('LANDING', 'LANDED')" "agent 3 stays down"
check "st('sim')['vehicle_3_landed'] == 1" "the sim saw vehicle 3 land"
check "all(st('agent-%d' % i)['mode'] == 'FLOCKING' for i in (2,4,5))" "the others still flock"
check 's["unsafe_steps"] == 0 and min(pair_distances()) >= 0.24' "no unsafe step; everyone >= 0.24 m apart, vehicle 3 included"
