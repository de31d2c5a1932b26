#!/usr/bin/env bash
# Killing one agent mid-run (SIGKILL) leaves the others flocking and safe (issue 9, item 2): its
# airframe hovers on (the sim holds it, then lands it 5 s later), so the others keep it in their
# cliques as an obstacle, at its pose, until it is on the ground, and stay >= 2 r_coll = 0.24 m
# from everyone, vehicle 4 included. Distances are checked twice: from the monitor (which records
# vehicle 4 from its pose once its state stops) and from the sim's own pose topic (flock-ctl echo).
source "$(dirname "$0")/lib.sh"
DOM=$((102 + DOMAIN_SHIFT))
"$BIN/flock-ctl" echo pose --domain "$DOM" --swarm it-kill --duration 150 > "$WORK/pose.txt" 2>"$WORK/echo.err" &
PIDS+=($!)
ECHO=$!
"$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration 45 --out "$WORK/run" --domain "$DOM" \
  --swarm it-kill --no-plot --log-level info --fault 28:kill:4 > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
kill "$ECHO" 2>/dev/null || true
wait "$ECHO" 2>/dev/null || true
KILL_T=28.0
check 'any(c["name"] == "agent-4" and c["last_exit"] == "signal 9" for c in sup["children"])' "agent 4 was killed"
check 'sup["unexpected_exits"] == 0' "no other process died"
# Their mode 1 s before the run's end (the supervisor stops the sim first, so the last status can
# be a shutdown HOLD (pose-lost)), and no landing.
check 'all([e for e in st("agent-%d" % i)["events"] if e["t_s"] < sup["start_wall_s"] + 44][-1]["text"].split(" -> ")[1].startswith("FLOCKING") and not any("LANDING" in e for e in events("agent-%d" % i)) for i in (2,3,5,6,7))' \
      "the others still flock, and none landed"
check 'all("vehicle 4 lost" in log("agent-%d" % i) and "kept in the clique as an obstacle at its pose" in log("agent-%d" % i) for i in (2,3,5,6,7))' \
      "every agent kept vehicle 4 as an obstacle at its pose"
check 'all("vehicle 4 is on the ground" in log("agent-%d" % i) for i in (2,3,5,6,7))' "… until it was on the ground"
# The monitor: vehicle 4 stays in the record (mode LOST, from its pose) while it is airborne.
check 'sum(1 for r in rows() if r["id"] == "4" and r["mode"] == "LOST" and float(r["t_s"]) < '$KILL_T' + 5) >= 50' \
      "the monitor records vehicle 4 from its pose after the kill (mode LOST)"
check 'all(float(r["pz_m"]) > 0.15 for r in rows() if r["id"] == "4" and r["mode"] == "LOST")' "… only while it is airborne"
check 'min(pair_distances()) >= 0.24' "everyone >= 0.24 m apart throughout, vehicle 4 included (monitor)"
check 's["d_min_m"] >= 0.24 and s["unsafe_steps"] == 0' "the summary's d_min counts every airframe"
# The sim's own poses, independent of any DDS node under test.
check 'len(pose_pairs()) > 1000' "the sim's poses were echoed"
check 'sum(1 for t, d, a, b in pose_pairs() if 4 in (a, b) and t > sup["start_wall_s"] + '$KILL_T' + 1) > 100' \
      "vehicle 4 was airborne after the kill (sim poses)"
check 'min(d for t, d, a, b in pose_pairs() if t > sup["start_wall_s"]) >= 0.24' \
      "every airborne pair >= 0.24 m apart, vehicle 4 included (sim poses)"
# The dead airframe now stays in the flock's way while it hovers and descends (about 7 s after the
# kill), and the flock parts around it during the S-turn: order over the last 10 s measured 0.945
# and 0.965 on a quiet machine and 0.898 with another test suite running beside it. The check is
# that the others are still a flock (a flock that fell apart scores about 0.5), not a tight one.
check '(lambda o: sum(o)/len(o))([float(r["order"]) for r in rows() if float(r["t_s"]) > 35]) >= 0.85' "order over the last 10 s >= 0.85"
