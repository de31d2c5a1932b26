#!/usr/bin/env bash
# Only the leader loses its pose (issue 9, item 3). The leader hovers blind (HOLD, pose-lost) and
# lands; its state keeps the stamp of its last pose and a zero velocity (it no longer knows how it
# moves); its followers count a leader in HOLD (pose-lost) / LANDING / LANDED as lost, so they hold
# (HOLD, leader-lost) within pose_timeout_s plus a few steps, stay there while it is down, and keep
# >= 2 r_coll = 0.24 m from everyone, the leader included.
source "$(dirname "$0")/lib.sh"
DOM=$((111 + DOMAIN_SHIFT))
"$BIN/flock-ctl" echo state --domain "$DOM" --swarm it-lpose --duration 150 > "$WORK/state.txt" 2>"$WORK/echo.err" &
PIDS+=($!)
ECHO=$!
"$BIN/flock-swarm" --vehicles 5 --preset paper-tuned --duration 22 --out "$WORK/run" --domain "$DOM" \
  --swarm it-lpose --no-plot --log-level info --fault 12:drop-pose:1 > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
kill "$ECHO" 2>/dev/null || true
wait "$ECHO" 2>/dev/null || true
DT=0.05  # control period of paper-tuned
check "'FLOCKING -> HOLD (pose-lost)' in events('leader') and 'HOLD -> LANDING (pose-lost)' in events('leader')" \
      "the leader hovered, then landed"
check "st('sim')['vehicle_1_landed'] == 1" "the sim saw the leader land"
# The leader's state after its pose stopped: stamped with its last pose, velocity zero. (States
# stamped more than 0.5 s before the stop belong to earlier pose-lost blips under load.)
check "[q['stamp_s'] for q in echoed('state.txt') if q['id'] == 1 and q['mode'] in ('HOLD', 'LANDING', 'LANDED') and q['stamp_s'] > st('sim')['pose_dropped_t_s'] - 0.5] != []" \
      "the leader's states after the pose loss were echoed"
check "len({q['stamp_s'] for q in echoed('state.txt') if q['id'] == 1 and q['mode'] in ('HOLD', 'LANDING', 'LANDED') and q['stamp_s'] > st('sim')['pose_dropped_t_s'] - 0.5}) == 1" \
      "every leader state since the pose loss carries one stamp (its last pose's)"
check "all(q['stamp_s'] <= st('sim')['pose_dropped_t_s'] + 0.002 for q in echoed('state.txt') if q['id'] == 1 and q['mode'] in ('HOLD', 'LANDING', 'LANDED') and q['stamp_s'] > st('sim')['pose_dropped_t_s'] - 0.5)" \
      "… which is no later than the pose stream's stop"
check "all(q['v'] == (0.0, 0.0, 0.0) for q in echoed('state.txt') if q['id'] == 1 and q['mode'] in ('HOLD', 'LANDING', 'LANDED') and q['stamp_s'] > st('sim')['pose_dropped_t_s'] - 0.5)" \
      "the leader's velocity is zero once its pose is lost"
for i in 2 3 4 5; do
  check "'FLOCKING -> HOLD (leader-lost)' in events('agent-$i')" "agent $i held"
  check "min(e['t_s'] for e in st('agent-$i')['events'] if e['text'] == 'FLOCKING -> HOLD (leader-lost)') - st('sim')['pose_dropped_t_s'] <= fs['pose_timeout_s'] + 3*$DT + 0.1" \
        "agent $i held within pose_timeout_s (+3 steps +0.1 s for transport and load) of the leader's pose loss"
  check "st('agent-$i')['mode'] == 'HOLD' and st('agent-$i')['reason'] == 'leader-lost'" "agent $i still holds at the end"
done
check 'min(pair_distances()) >= 0.24' "everyone >= 0.24 m apart throughout, the leader included"
check 's["d_min_m"] >= 0.24 and s["unsafe_steps"] == 0' "no unsafe step"
