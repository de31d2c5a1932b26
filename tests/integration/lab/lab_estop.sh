#!/usr/bin/env bash
# Issue 9, items 1 and 5, in the virtual lab (flock-mocap-bridge and flock-tello-bridge in the loop).
# While the swarm flies, an operator whose clock runs 60 s ahead sends START; then a normal
# operator's EMERGENCY_STOP reaches every emulated Tello as `emergency` within 100 ms through
# flock-tello-bridge, and flock-ctl reports every vehicle in EMERGENCY. A TAKEOFF after it brings
# every drone back up, and no EMERGENCY command still in flight switches a motor off again.
source "$(dirname "$0")/lib.sh" "$@"
start_lab
takeoff
ctl start --wait-s 3 --expect-vehicles "$VEHICLES"
wait_flying_commands 20
"$BIN/flock-ctl" start "${COMMON[@]}" --stamp-offset-s 60 --result-wait-s 1 > "$WORK/ctl-skewed.out" 2>&1 || true
# The e-stop follows the skewed START once every agent has received (and refused) it.
wait_for "all('s in the future' in log('agent-%d' % i) for i in range(2, $VEHICLES + 1))" 10 \
  "every agent received the future-stamped START"
"$BIN/flock-ctl" estop "${COMMON[@]}" --expect-vehicles "$VEHICLES" > "$WORK/estop.out" 2>&1 \
  || fail "flock-ctl estop did not report every vehicle stopped: $(cat "$WORK/estop.out")"
cat "$WORK/estop.out"
SENT=$(sed -n 's/.* at wall \([0-9.]*\) s;.*/\1/p' "$WORK/estop.out")
[ -n "$SENT" ] || fail "no send time in flock-ctl's output"
wait_for "sim.get('landed') == $VEHICLES" 10 "every motor is off"
wait_rewritten
IDS="range(1, $VEHICLES + 1)"
name() { echo "('leader' if i == 1 else 'agent-%d' % i)"; }
first_off() { echo "min(e['t_s'] for e in st('sim')['events'] if e['text'] == 'vehicle %d motors-off' % i)"; }
check "all(sim['vehicle_%d_flight' % i] == 'motors-off' for i in $IDS)" "every emulated Tello switched its motors off"
check "all($(first_off) - $SENT <= 0.100 for i in $IDS)" "every Tello got \`emergency\` within 100 ms of the e-stop"
check "all(st($(name))['mode'] == 'EMERGENCY' for i in $IDS)" "every agent and the leader are in EMERGENCY"
check "all('vehicle %d: EMERGENCY_STOP: motors off' % i in log('tello-bridge') for i in $IDS)" \
      "flock-tello-bridge applied the EMERGENCY_STOP mission to every drone"
py "'MEASURED (lab e-stop): Tello emergency %.1f .. %.1f ms after the send' % (min($(first_off) - $SENT for i in $IDS) * 1e3, max($(first_off) - $SENT for i in $IDS) * 1e3)"

# Re-arm: TAKEOFF after the e-stop. The agents leave EMERGENCY only when their TAKEOFF arrives,
# so EMERGENCY commands are still in flight as the bridge takes off: they must not count.
ctl takeoff --wait-s 15 --expect-readers "$MISSION_READERS"
wait_for "sim.get('flying') == $VEHICLES" 20 "every vehicle took off again"
sleep 3  # not a synchronisation: they fly on for 3 s, then the checks below
wait_rewritten sim
check "all(sim['vehicle_%d_flight' % i] == 'flying' for i in $IDS)" "every vehicle still flies 3 s after the re-takeoff"
check "all(sum(1 for e in st('sim')['events'] if e['text'] == 'vehicle %d motors-off' % i) == 1 for i in $IDS)" \
      "no motor went off again after the TAKEOFF"
check "all(st($(name))['mode'] == 'WAITING' for i in $IDS)" "every agent re-armed (WAITING)"
