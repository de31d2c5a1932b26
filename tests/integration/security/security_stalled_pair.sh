#!/usr/bin/env bash
# A secure pair that never authenticates (docs/security.md, "Handshakes that stall"): agent 3
# drops every DDS-Security handshake message it sends to agent 5 (--dds-stall-handshake-with, a
# fault injection), so neither ever hears the other's state, whatever the recovery does. Both
# still see each other's pose (the sim's, authenticated with both): each must fly around the other
# as an obstacle, never as if it were absent. flock-swarm names the pair and starts only because
# --allow-missing 2 says so; the stalled peer is logged once at warn, naming it. (In flight, the
# recoveries this pair causes, at most 3 a side, make new participants, whose handshakes with the
# others can stall again for a while: the test does not ask every other pair to be authenticated
# at the end.)
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((151 + DOMAIN_SHIFT))
"$BIN/flock-swarm" --secure --vehicles 7 --preset paper-tuned --duration 40 --out "$WORK/run" --domain "$DOM" \
  --swarm it-stall --dds-profile udp_only --no-plot --log-level info --allow-missing 2 \
  --vehicle-arg "3=--dds-stall-handshake-with=flock-agent-5" > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
check 're.search(r"starting without vehicle 3 \(agent-3\) is not connected to vehicle\(s\) 5 on DDS", out("swarm.out"))' \
  "flock-swarm names agent 3, not connected to agent 5"
check 're.search(r"starting without vehicle 5 \(agent-5\) is not connected to vehicle\(s\) 3 on DDS", out("swarm.out"))' \
  "flock-swarm names agent 5, not connected to agent 3"
check 'not re.search(r"starting without vehicle [124567] ", out("swarm.out").replace("vehicle 5 (agent-5)", ""))' \
  "no other vehicle is named: every other pair authenticated before START"
check 're.search(r"\[warning\] security: participant \S+ \(.flock-agent-5., /CN=agent-5/OU=agent 5/O=flock, at UDPv4:\S+\) is still not authenticated", log("agent-3"))' \
  "agent 3 logs the stalled peer at warn, with its name, certificate subject and locator"
check 're.search(r"is still not authenticated", log("agent-5")) and "flock-agent-3" in log("agent-5")' \
  "agent 5 logs its stalled peer too"
# The obstacle: each sees the other's airframe (a pose, no state) and no state of it.
check '5 in st("agent-3")["unseen_airframe_ids"] and 5 not in st("agent-3")["others_alive_ids"]' \
  "agent 3 holds agent 5 as an airframe without a state (an obstacle)"
check '3 in st("agent-5")["unseen_airframe_ids"] and 3 not in st("agent-5")["others_alive_ids"]' \
  "agent 5 holds agent 3 as an airframe without a state (an obstacle)"
check 'any(p["name"] == "flock-agent-5" and p["state"] == "pending" for p in st("agent-3")["dds_peers"])' \
  "agent 3's status file lists agent 5 as pending"
check 'all(st(n)["dds_recoveries"] <= 3 for n in ["agent-3", "agent-5"])' "at most 3 recoveries for the one stalled peer"
check 'all(st(n)["mode"] == "FLOCKING" for n in ["leader"] + ["agent-%d" % i for i in range(2, 8)])' \
  "every vehicle flew its mission to the end"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["d_min_m"] >= 0.24' "d_min >= 0.24 m"
check 'sup["unexpected_exits"] == 0' "no process died"
echo "PASS: security_stalled_pair"
