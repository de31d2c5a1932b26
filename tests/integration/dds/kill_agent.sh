#!/usr/bin/env bash
# Killing one agent mid-run (SIGKILL) leaves the others flocking and safe: they drop it from their
# neighbours, stay in FLOCKING, and the flock keeps d_min >= 0.24 m with no unsafe step.
source "$(dirname "$0")/lib.sh"
"$BIN/flock-swarm" --vehicles 7 --preset paper-tuned --duration 45 --out "$WORK/run" --domain $((102 + DOMAIN_SHIFT)) \
  --swarm it-kill --no-plot --log-level info --fault 28:kill:4 > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
check 'any(c["name"] == "agent-4" and c["last_exit"] == "signal 9" for c in sup["children"])' "agent 4 was killed"
check 'sup["unexpected_exits"] == 0' "no other process died"
check 'all(st("agent-%d" % i)["mode"] == "FLOCKING" for i in (2,3,5,6,7))' "the others still flock"
check 'all("vehicle 4 dropped from the neighbours" in log("agent-%d" % i) for i in (2,3,5,6,7))' "every agent dropped vehicle 4"
# The killed vehicle is out of the swarm (the sim hovers and then lands it); the others must stay
# 2 r_coll = 0.24 m apart from each other all along.
check 'min(pair_distances(exclude={4})) >= 0.24' "the others stay >= 0.24 m apart throughout"
check 'min(pair_distances(until_t=28.0)) >= 0.24' "everyone >= 0.24 m apart before the kill"
check 'all(r["id"] != "4" for r in rows() if float(r["t_s"]) > 29.5)' "vehicle 4 gone from the monitor"
check '(lambda o: sum(o)/len(o))([float(r["order"]) for r in rows() if float(r["t_s"]) > 35]) >= 0.9' "order over the last 10 s >= 0.9"
