#!/usr/bin/env bash
# Issue 9, items 5 and 6, on flock-sim alone (no agent: flock-ctl inject plays the commander).
# (Part 3 below: a runtime duplicate id silences the agent; part 4: a jog is clamped to v_max.)
# 1. A velocity command of a mode no IDL value has is not flown: the vehicle hovers (before: the
#    sim flew its 0.5 m/s).
# 2. After an e-stop, a TAKEOFF is not undone by EMERGENCY-mode commands still in flight: with
#    EMERGENCY commands for vehicle 2 streaming across the TAKEOFF, both vehicles take off and stay
#    up (before: vehicle 2's motors went off again within one command period).
source "$(dirname "$0")/lib.sh"
D=(--domain $((110 + DOMAIN_SHIFT)) --swarm it-arming)
mkdir -p "$WORK/run/status"
"$BIN/flock-sim" --vehicles 2 "${D[@]}" --status-file "$WORK/run/status/sim.json" > "$WORK/sim.log" 2>&1 & PIDS+=($!)
wait_for "st('sim')['vehicles'] == 2" 20 "the sim is up"
C=("$BIN/flock-ctl" inject "${D[@]}" --id 2)
# pos ID AXIS: the vehicle's latest position on the pose topic (0 = x, 2 = z).
pos() {
  "$BIN/flock-ctl" echo pose "${D[@]}" --count 8 --duration 5 \
    | sed -n "s/^pose id $1 .* p (\([-0-9.]*\), \([-0-9.]*\), \([-0-9.]*\)).*/\1 \2 \3/p" | tail -1 \
    | awk -v a="$2" '{print $(a + 1)}'
}

# 1. Unknown mode: 0.6 s of 0.5 m/s commands in mode 17 must leave vehicle 2 where it was.
X0=$(pos 2 0)
[ -n "$X0" ] || fail "no pose of vehicle 2"
"${C[@]}" --topic velocity_command --kind mode --count 30 --rate-hz 50
X1=$(pos 2 0)
echo "vehicle 2 x before $X0 m, after $X1 m"
python3 -c "import sys; sys.exit(0 if abs($X1 - $X0) < 0.05 else 1)" \
  || fail "vehicle 2 flew a command of unknown mode (x $X0 -> $X1 m)"
echo "ok:   a command of unknown mode is not flown (vehicle 2 hovers)"
check "st('sim')['samples_rejected'] >= 30" "every command of unknown mode was rejected and counted"
grep -q "mode 17 unknown" "$WORK/sim.log" || fail "the rejection does not name the bad mode"

# 2. E-stop, then TAKEOFF while an e-stopped commander's EMERGENCY commands are still arriving.
"$BIN/flock-ctl" estop "${D[@]}" --expect-readers 1 --result-wait-s 0 > "$WORK/estop.out" 2>&1 || true
wait_for "st('sim')['vehicle_1_motors_off'] == 1 and st('sim')['vehicle_2_motors_off'] == 1" 10 "the e-stop switched every motor off"
"${C[@]}" --topic velocity_command --kind emergency --count 100 --rate-hz 50 > "$WORK/inject.out" 2>&1 &
INJ=$!
PIDS+=($INJ)
C0=$(value "st('sim')['vehicle_2_commands']")
wait_for "st('sim')['vehicle_2_commands'] >= $C0 + 3" 10 "the EMERGENCY commands arrive"
"$BIN/flock-ctl" takeoff "${D[@]}" --expect-readers 1 > "$WORK/takeoff.out" 2>&1 || fail "takeoff: $(cat "$WORK/takeoff.out")"
kill -0 "$INJ" 2>/dev/null || fail "the EMERGENCY commands stopped before the TAKEOFF was acknowledged"
echo "ok:   EMERGENCY commands kept arriving after the TAKEOFF"
wait "$INJ" || fail "the injector failed"
wait_rewritten sim  # a sim status from after the last EMERGENCY command
cat "$WORK/takeoff.out"
check "st('sim')['vehicle_1_motors_off'] == 0 and st('sim')['vehicle_2_motors_off'] == 0" "no motor went off again after the TAKEOFF"
Z1=$(pos 1 2)
Z2=$(pos 2 2)
python3 -c "import sys; sys.exit(0 if $Z1 > 0.5 and $Z2 > 0.5 else 1)" || fail "not both vehicles up (z $Z1, $Z2 m)"
echo "ok:   both vehicles are up (z $Z1, $Z2 m)"

# 3. Item 5: a second writer of vehicle 2's id while agent 2 runs: agent 2 stops commanding
#    (sim: vehicle 2's command count stalls), names the writer, and resumes once it is gone.
"$BIN/flock-agent" --id 2 "${D[@]}" > "$WORK/agent-2.log" 2>&1 & PIDS+=($!)
C0=$(value "st('sim')['vehicle_2_commands']")
wait_for "st('sim')['vehicle_2_commands'] >= $C0 + 20" 20 "agent 2 commands vehicle 2"
"${C[@]}" --topic state --kind duplicate-id --count 100 --rate-hz 20 > "$WORK/dup.out" 2>&1 &
DUP=$!
PIDS+=($DUP)
wait_for "'another writer' in out('agent-2.log')" 10 "agent 2 noticed the other writer of its id"
# A command agent 2 sent just before it stopped may still be in flight: N1 comes from a sim status
# written at least 0.2 s (generous for loopback) after agent 2 logged the stop.
STOPPED_T=$(date +%s.%N)
wait_for "mtime('sim') > $STOPPED_T + 0.2" 10 "a sim status written 0.2 s after agent 2 stopped"
N1=$(value "st('sim')['vehicle_2_commands']")
sleep 1.0  # the observation window: 1 s of the other writer, in which no command may reach the sim
wait_rewritten sim
N2=$(value "st('sim')['vehicle_2_commands']")
kill -0 "$DUP" 2>/dev/null || fail "the duplicate writer stopped too early to judge"
echo "vehicle 2 commands while the duplicate writes: $N1 -> $N2"
[ "$N2" = "$N1" ] || fail "agent 2 kept commanding while another writer published its id ($N1 -> $N2)"
echo "ok:   agent 2 stopped commanding while another writer published its id"
grep -q "another writer (.*) publishes the state of vehicle 2" "$WORK/agent-2.log" || fail "the error does not name the writer"
echo "ok:   the error names the other writer"
wait "$DUP" || true
wait_for "st('sim')['vehicle_2_commands'] >= $N2 + 20" 10 "agent 2 resumes once the other writer is gone"
echo "ok:   agent 2 resumed once the other writer was gone"

# 4. Item 6: a jog asking 2 m/s flies at most v_max (paper-tuned: 0.35 m/s, config/presets), not 2 m/s.
VMAX=0.35
JOG_S=1.5
JX0=$(pos 2 0)
"$BIN/flock-ctl" jog --id 2 --vx 2.0 --duration "$JOG_S" "${D[@]}" --expect-readers 2 > "$WORK/jog.out" 2>&1 \
  || fail "jog not applied: $(cat "$WORK/jog.out")"
T0=$SECONDS
# Not a synchronisation: the jog flies for JOG_S, then 1 s more lets the vehicle's own lag end;
# the bound below covers this whole window, whatever its length.
sleep "$JOG_S"
sleep 1.0
JX1=$(pos 2 0)
WINDOW_S=$((SECONDS - T0 + 2))  # whole seconds, rounded up generously (pose reads take time too)
echo "vehicle 2 x before the jog $JX0 m, after $JX1 m (window < $WINDOW_S s)"
# Bound: nothing here commands more than v_max (the jog, then HOLD's controller), over the whole
# window between the two pose reads; a 2 m/s jog flown as asked covers 3 m in its 1.5 s alone.
python3 -c "import sys; sys.exit(0 if abs($JX1 - $JX0) <= $VMAX * $WINDOW_S else 1)" \
  || fail "the jog flew faster than v_max (x $JX0 -> $JX1 m within $WINDOW_S s)"
python3 -c "import sys; sys.exit(0 if $JX1 - $JX0 >= 0.2 else 1)" || fail "the jog did not move vehicle 2 ($JX0 -> $JX1 m)"
echo "ok:   a 2 m/s jog moved vehicle 2 by $(python3 -c "print(round($JX1 - $JX0, 3))") m in $JOG_S s (v_max $VMAX m/s)"
