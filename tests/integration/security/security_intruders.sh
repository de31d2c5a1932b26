#!/usr/bin/env bash
# Intruders against a secure swarm (flock-swarm --secure, 4 vehicles, UDP only):
#  - a participant with no certificate, on the same domain and swarm, reads nothing, and its
#    HOLD, pose and velocity samples change nothing;
#  - an operator certificate of another CA is refused (reads nothing, its HOLD changes nothing);
#  - agent 3's valid identity cannot send ESTOP, START or JOG (its permissions grant no mission_command);
#  - agent 3's identity cannot publish state or velocity_command for vehicle 4: the others drop
#    and count it (rejected_not-owner), vehicle 4 is not e-stopped;
#  - positive control: the swarm's own operator enclave reads the states.
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((146 + DOMAIN_SHIFT))
P=(--domain "$DOM" --swarm it-intr --dds-profile udp_only)
KS="$WORK/keystore"
"$BIN/flock-swarm" --secure --keystore "$KS" --vehicles 4 --preset paper-tuned --duration 40 --out "$WORK/run" "${P[@]}" \
  --no-plot --log-level info > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
wait_for "'START' in out('swarm.out')" 60 "the secure swarm started"
# The intruders meet a flying swarm: their HOLD, e-stop or bad samples would show in these modes.
wait_flocking leader agent-2 agent-3 agent-4 20
CTL="$BIN/flock-ctl"
count_states() { grep -c "^state id" "$1" || true; }

# Positive control: the operator enclave of this keystore reads every vehicle.
"$CTL" echo state --count 20 --duration 5 "${P[@]}" --security "$KS/enclaves/monitor" > "$WORK/op-echo.txt" 2>&1 || true
[ "$(count_states "$WORK/op-echo.txt")" -ge 20 ] || fail "the swarm's own operator read $(count_states "$WORK/op-echo.txt") states"
echo "ok:   the operator enclave reads the states ($(count_states "$WORK/op-echo.txt"))"

# No certificate at all.
"$CTL" echo state --duration 4 "${P[@]}" > "$WORK/nocert-echo.txt" 2>&1 || true
[ "$(count_states "$WORK/nocert-echo.txt")" -eq 0 ] || fail "a participant without a certificate read states"
echo "ok:   without a certificate: 0 states read"
"$CTL" hold --wait-s 2 --result-wait-s 2 "${P[@]}" > "$WORK/nocert-hold.txt" 2>&1 || true
"$CTL" inject --topic velocity_command --kind emergency --id 3 --count 20 "${P[@]}" > "$WORK/nocert-cmd.txt" 2>&1 || true
"$CTL" inject --topic pose --kind range --id 2 --count 20 "${P[@]}" > "$WORK/nocert-pose.txt" 2>&1 || true

# An operator of another keystore (another identity CA and permissions CA).
bash "$SRC/scripts/keystore.sh" create "$WORK/other" > /dev/null
bash "$SRC/scripts/keystore.sh" enclave "$WORK/other" op operator > /dev/null
"$CTL" echo state --duration 4 "${P[@]}" --security "$WORK/other/enclaves/op" > "$WORK/otherca-echo.txt" 2>&1 || true
[ "$(count_states "$WORK/otherca-echo.txt")" -eq 0 ] || fail "an operator of another CA read states"
echo "ok:   another CA's operator: 0 states read"
"$CTL" hold --wait-s 2 --result-wait-s 2 "${P[@]}" --security "$WORK/other/enclaves/op" > "$WORK/otherca-hold.txt" 2>&1 || true

# Agent 3's identity: no missions.
for m in estop start "jog --id 2 --vx 0.3 --duration 1"; do
  set +e
  # shellcheck disable=SC2086
  "$CTL" $m --wait-s 2 --result-wait-s 2 "${P[@]}" --security "$KS/enclaves/agent-3" > "$WORK/agent3-mission.txt" 2>&1
  RC=$?
  set -e
  [ "$RC" -ne 0 ] || fail "flock-ctl $m with agent 3's enclave exited 0"
done
echo "ok:   agent 3's identity cannot create a mission writer (estop, start, jog refused)"

# Agent 3's identity claims vehicle 4.
"$CTL" inject --topic state --kind duplicate-id --id 4 --count 20 "${P[@]}" --security "$KS/enclaves/agent-3" \
  > "$WORK/agent3-state.txt" 2>&1 || fail "agent 3's identity could not write state at all"
"$CTL" inject --topic velocity_command --kind emergency --id 4 --count 20 "${P[@]}" --security "$KS/enclaves/agent-3" \
  > "$WORK/agent3-cmd.txt" 2>&1 || fail "agent 3's identity could not write velocity_command at all"

wait "$SWARM" || fail "flock-swarm exited $?"
check 'all(st(n)["mode"] == "FLOCKING" for n in ["leader", "agent-2", "agent-3", "agent-4"])' \
  "nobody held, landed or e-stopped: every vehicle still FLOCKING"
check 'all(st("agent-%d" % i)["rejected_out-of-range"] == 0 for i in (2, 3, 4))' \
  "the uncertified out-of-range poses never reached an agent"
check 'all(st(n)["rejected_not-owner"] >= 1 for n in ["agent-2", "leader"])' \
  "agent 3's states for vehicle 4 were dropped and counted by the others"
check 'st("sim")["rejected_not-owner"] >= 1' "agent 3's velocity commands for vehicle 4 were dropped and counted by the sim"
check 'log("sim").count("rejected velocity_command sample (id 4): not-owner") == 1' "logged once, naming the id"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 'sup["unexpected_exits"] == 0' "no process died"
check 'any("refused participant" in log(n) for n in ["sim", "leader", "agent-2"])' "the other CA's participant was refused (logged)"
