#!/usr/bin/env bash
# A stalled secure handshake heals without a person (docs/security.md, "Handshakes that stall"):
# agent 3's first participant drops every handshake message it sends to agent 5
# (--dds-stall-handshake-with, --dds-stall-handshake-once), every process started at once. The
# pair is reported, a participant is re-created (agent 3's or agent 5's, by the rule), and the swarm
# assembles: flock-swarm sends START only once every vehicle hears every other. In flight, agents 4
# and 6 are SIGKILLed at the same moment and restarted together 2 s later (two drone computers
# rebooting together): both rejoin and fly FLOCKING again. No unsafe step throughout.
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((152 + DOMAIN_SHIFT))
"$BIN/flock-swarm" --secure --vehicles 7 --preset paper-tuned --duration 45 --out "$WORK/run" --domain "$DOM" \
  --swarm it-heal --dds-profile udp_only --no-plot --log-level info \
  --vehicle-arg "3=--dds-stall-handshake-with=flock-agent-5" --vehicle-arg "3=--dds-stall-handshake-once" \
  --fault 15:kill:4 --fault 15:kill:6 --fault 17:restart:4 --fault 17:restart:6 > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
wait_for '"START" in out("swarm.out")' 70 "the swarm assembled and started"
check '"starting without" not in out("swarm.out")' "flock-swarm started with every vehicle"
check 'any("re-creating this process" in log(n) for n in ("agent-3", "agent-5"))' \
  "agent 3 or agent 5 re-created its participant"
check 'any(re.search(r"still not authenticated \d+ s after its discovery", log(n)) for n in ("agent-3", "agent-5"))' \
  "the stalled pair was logged at warn"
# Two agents killed 15 s into the mission and restarted at 17 s: back in FLOCKING within 30 s.
wait_mission_t 18 40
check 'sum(1 for l in out("swarm.out").splitlines() if re.search(r"started agent-[46] ", l)) == 4' \
  "agents 4 and 6 were started twice each (killed, restarted)"
wait_for 'all(st(n)["steps"] < 200 for n in ("agent-4", "agent-6"))' 10 "the restarted agents write their status"
wait_for 'all(st(n)["mode"] == "FLOCKING" and len(st(n)["others_alive_ids"]) == 6 for n in ("agent-4", "agent-6"))' 30 \
  "agents 4 and 6, restarted together, hear every other vehicle and flock again"
wait "$SWARM" || fail "flock-swarm exited $?"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["d_min_m"] >= 0.24' "d_min >= 0.24 m"
check 'sup["unexpected_exits"] == 0' "no process died"
check 'all(len(st(n)["others_alive_ids"]) == 6 for n in ["leader"] + ["agent-%d" % i for i in range(2, 8)])' \
  "at the end every vehicle hears the 6 others"
check 'all(st(n)["dds_peers_pending"] == 0 for n in ["leader"] + ["agent-%d" % i for i in range(2, 8)])' \
  "no DDS peer pending at the end"
echo "PASS: security_recovery"
