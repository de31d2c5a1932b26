#!/usr/bin/env bash
# Issue 12, item 5, against emulated Tellos: a secure virtual lab (every process with its own
# enclave of one keystore, UDP only) flies 3 vehicles through flock-mocap-bridge and
# flock-tello-bridge. Then:
#  - a participant with no certificate sends EMERGENCY_STOP, EMERGENCY velocity commands for every
#    vehicle and out-of-range poses: no Tello gets `emergency`, every motor stays on, every vehicle
#    stays FLOCKING and no agent counts a bad pose;
#  - agent 3's valid identity sends EMERGENCY velocity commands for vehicle 2: flock-tello-bridge
#    drops them and logs it (not-owner), and drone 2 keeps flying;
#  - positive control: the swarm's own operator e-stops the lab and every Tello gets `emergency`.
# A lost secure handshake (Fast DDS 2.9 never retries one, docs/security.md "Limits") can keep a
# vehicle from flocking on a loaded host: the processes heal it (docs/security.md), and the test waits
# for the swarm to assemble.
VEHICLES=3
source "$(dirname "$0")/lib.sh" "$@"
KS="$WORK/keystore"
ks() { bash "$SRC/scripts/keystore.sh" "$@" > /dev/null; }
ks create "$KS"
ks enclave "$KS" mocap-bridge mocap-bridge
ks enclave "$KS" tello-bridge tello-bridge
ks enclave "$KS" leader leader --id 1
for i in $(seq 2 "$VEHICLES"); do ks enclave "$KS" "agent-$i" agent --id "$i"; done
ks enclave "$KS" operator operator
UDP=(--dds-profile udp_only)
COMMON+=("${UDP[@]}")
sec() { echo --security "$KS/enclaves/$1"; }

start sim flock-sim "${COMMON[@]}" --vehicles "$VEHICLES" --seed 1 --emulate-lab --lab-unicast \
  --lab-natnet-ip 127.0.0.1 --lab-command-port "$NATNET_PORT" --lab-data-port $((NATNET_PORT + 1)) \
  --lab-tello-port "$TELLO_PORT" --lab-state-port "$STATE_PORT" --lab-yaw-step-deg 72 \
  --status-file "$RUN/status/sim.json"
wait_for "sim.get('vehicles') == $VEHICLES" 15 "the lab is up"
# Secure participants start 1 s apart, as flock-swarm --secure starts them (fewer handshakes at once).
# shellcheck disable=SC2046
start mocap-bridge flock-mocap-bridge "${COMMON[@]}" $(mocap_args) $(sec mocap-bridge) --require-security
sleep 1
# shellcheck disable=SC2046
start tello-bridge flock-tello-bridge "${COMMON[@]}" $(tello_args) $(sec tello-bridge) --require-security
sleep 1
# shellcheck disable=SC2046
start leader flock-leader "${COMMON[@]}" --id 1 --status-file "$RUN/status/leader.json" $(sec leader) --require-security
for i in $(seq 2 "$VEHICLES"); do
  sleep 1
  # shellcheck disable=SC2046
  start "agent-$i" flock-agent "${COMMON[@]}" --id "$i" --status-file "$RUN/status/agent-$i.json" \
    $(sec "agent-$i") --require-security
done
OP=(--security "$KS/enclaves/operator")
COMMON_PLAIN=("${COMMON[@]}")
COMMON+=("${OP[@]}")  # ctl (lib.sh) is the swarm's operator from here on
# Started one after another by hand, as a lab does: a stalled handshake is healed by the processes
# (docs/security.md), so the swarm assembles before the mission.
names=(leader)
for i in $(seq 2 "$VEHICLES"); do names+=("agent-$i"); done
wait_assembled "${names[@]}" 70
# Every drone flies its agent's commands (all at once off the hover rc at some moment).
takeoff
ctl start --wait-s 5 --expect-vehicles "$VEHICLES"
wait_flying_commands 25
wait_for "all(sim.get('vehicle_%d_rc' % i, 'rc 0 0 0 0') != 'rc 0 0 0 0' for i in range(1, $VEHICLES + 1))" 20 \
  "every drone flies its agent's commands"
check "'watchdog_land' not in log('tello-bridge')" "no drone was landed for want of commands"
IDS="range(1, $VEHICLES + 1)"
name() { echo "('leader' if i == 1 else 'agent-%d' % i)"; }

# The intruder without a certificate: same domain, same swarm, same transport.
CTL="$BIN/flock-ctl"
"$CTL" estop "${COMMON_PLAIN[@]}" --wait-s 2 --result-wait-s 2 > "$WORK/nocert-estop.txt" 2>&1 || true
for i in $(seq 1 "$VEHICLES"); do
  "$CTL" inject --topic velocity_command --kind emergency --id "$i" --count 20 "${COMMON_PLAIN[@]}" \
    >> "$WORK/nocert-cmd.txt" 2>&1 || true
done
"$CTL" inject --topic pose --kind range --id 2 --count 20 "${COMMON_PLAIN[@]}" > "$WORK/nocert-pose.txt" 2>&1 || true
# Agent 3's identity, valid in this swarm, claims vehicle 2.
"$CTL" inject --topic velocity_command --kind emergency --id 2 --count 20 "${COMMON_PLAIN[@]}" \
  --security "$KS/enclaves/agent-3" > "$WORK/agent3-cmd.txt" 2>&1 \
  || fail "agent 3's identity could not write velocity_command at all: $(cat "$WORK/agent3-cmd.txt")"
sleep 1  # not a synchronisation: any sample let through has long reached a Tello by now
wait_rewritten
check "all(sim['vehicle_%d_flight' % i] == 'flying' for i in $IDS)" "every emulated Tello still flies (no \`emergency\` reached one)"
check "not any('motors-off' in e for e in events('sim'))" "no motor went off"
check "all(st($(name))['mode'] == 'FLOCKING' for i in $IDS)" "every vehicle still FLOCKING (the uncertified e-stop changed nothing)"
check "all(st('agent-%d' % i)['rejected_out-of-range'] == 0 for i in range(2, $VEHICLES + 1))" \
  "the uncertified out-of-range poses never reached an agent"
check "'rejected velocity_command sample (id 2): not-owner' in log('tello-bridge')" \
  "flock-tello-bridge dropped agent 3's commands for vehicle 2 and logged it, naming the id"
check "'motors off' not in log('tello-bridge')" "flock-tello-bridge never switched a motor off"

# Positive control: the swarm's own operator e-stops, and every Tello gets `emergency`.
"$CTL" estop "${COMMON[@]}" --expect-vehicles "$VEHICLES" > "$WORK/estop.out" 2>&1 \
  || fail "the operator's e-stop did not report every vehicle stopped: $(cat "$WORK/estop.out")"
wait_for "sim.get('landed') == $VEHICLES" 10 "the operator's e-stop switched every motor off"
# Two paths carry it to flock-tello-bridge: its own mission reader, and each vehicle's EMERGENCY
# velocity commands. Either is the e-stop working. The mission path needs flock-ctl and the bridge
# to have authenticated each other, which Fast DDS 2.9 sometimes never does on a loaded host (a lost
# final handshake message, docs/security.md); then the agents' commands carry it alone (a fresh
# clone's run: 'emergency' to every Tello within 0.35 s that way).
check "all(('vehicle %d: EMERGENCY_STOP: motors off' % i in log('tello-bridge')) or ('vehicle %d: EMERGENCY command: motors off' % i in log('tello-bridge')) for i in $IDS)" \
  "the operator's e-stop reached every drone through flock-tello-bridge (its mission reader or the vehicles' EMERGENCY commands)"
check "all(\"vehicle %d: command_ok 'emergency'\" % i in log('tello-bridge') for i in $IDS)" \
  "every emulated Tello acknowledged 'emergency'"
if ! grep -q "EMERGENCY_STOP: motors off" "$RUN/logs/tello-bridge.log"; then
  echo "note: flock-tello-bridge's mission reader did not get the e-stop (no authenticated match with flock-ctl); the vehicles' EMERGENCY commands carried it"
fi
