#!/usr/bin/env bash
# Certificate revocation (docs/security.md, "Revoking and re-keying"): a keystore with enclaves for
# a 3-vehicle swarm (sim, leader, agent-2, agent-3) and its operator; agent 3 is revoked
# (keystore.sh revoke). Then:
#  - every enclave, and one made after the revoke, carries the new CRL, which lists agent 3's serial;
#  - keystore.sh's revoke errors name the problem (revoked already, unknown enclave, not a
#    keystore), and an enclave that is not revoked cannot be made again;
#  - (a) agent 3 with its own enclave refuses to start (exit 2), naming the revocation;
#  - (b) agent 3 run anyway, from a copy of its enclave taken before the revoke (its CRL the old,
#    empty one, so its own check passes), is refused by every other process: the sim, the leader,
#    agent 2 and the monitor log "refused participant", nobody counts vehicle 3 as alive, the
#    monitor records vehicle 3 as LOST throughout (no state of it), the sim gets no velocity
#    command for vehicle 3; the revoked identity reads no state. The rest of the swarm flies (positive controls: leader and agent 2
#    see each other, the sim gets vehicle 2's commands);
#  - re-keying: keystore.sh enclave again gives agent 3 a new certificate (a new serial, the old one
#    still on the CRL), and that identity is admitted by the running swarm (it reads states).
# UDP only, one domain (150 plus FLOCK_TEST_DOMAIN_SHIFT). No retry: a secure handshake that Fast
# DDS 2.9 loses (docs/security.md, "Limits") fails the positive controls, and the test with them.
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((150 + DOMAIN_SHIFT))
P=(--domain "$DOM" --swarm it-revoke --dds-profile udp_only --preset paper-tuned --log-level info)
KS="$WORK/ks"
RUN="$WORK/run"
OLD3="$WORK/agent-3-before-revoke"
K() { bash "$SRC/scripts/keystore.sh" "$@" > /dev/null; }
crl_serials() { openssl crl -in "$1" -noout -text | sed -n 's/^ *Serial Number: *//p'; }
serial() { openssl x509 -in "$1" -noout -serial | sed 's/^serial=//'; }

K create "$KS"
for e in "sim sim" "leader leader" "agent-2 agent --id 2" "agent-3 agent --id 3" "monitor operator"; do
  # shellcheck disable=SC2086
  K enclave "$KS" $e
done
[ -z "$(crl_serials "$KS/public/identity_crl.pem")" ] || fail "a new keystore's CRL lists certificates"
cmp -s "$KS/public/identity_crl.pem" "$KS/enclaves/agent-2/identity_crl.pem" || fail "an enclave has no copy of the CRL"
echo "ok:   create makes an empty CRL and every enclave has it"
cp -r "$KS/enclaves/agent-3" "$OLD3"  # before the revoke: its CRL is the empty one
SERIAL3="$(serial "$KS/enclaves/agent-3/cert.pem")"

K revoke "$KS" agent-3
[ "$(crl_serials "$KS/public/identity_crl.pem")" = "$SERIAL3" ] ||
  fail "the CRL lists '$(crl_serials "$KS/public/identity_crl.pem")', not agent 3's serial $SERIAL3"
K enclave "$KS" late operator  # made after the revoke
for e in sim leader agent-2 agent-3 monitor late; do
  cmp -s "$KS/public/identity_crl.pem" "$KS/enclaves/$e/identity_crl.pem" || fail "enclave $e does not carry the new CRL"
done
echo "ok:   the CRL lists agent 3's serial $SERIAL3; every enclave carries it, one made after the revoke too"
expect revoke-twice 2 "enclave 'agent-3' is revoked already (certificate serial $SERIAL3" \
  bash "$SRC/scripts/keystore.sh" revoke "$KS" agent-3
expect revoke-unknown 2 "no enclave 'nobody' in '$KS'" bash "$SRC/scripts/keystore.sh" revoke "$KS" nobody
expect revoke-not-a-keystore 2 "'$WORK/nowhere' is not a keystore" bash "$SRC/scripts/keystore.sh" revoke "$WORK/nowhere" agent-3
expect enclave-not-revoked 2 "enclave '$KS/enclaves/agent-2' exists already and its certificate is not revoked" \
  bash "$SRC/scripts/keystore.sh" enclave "$KS" agent-2 agent --id 2

# (a) The revoked enclave: the process refuses to start and says why.
expect revoked-refuses-to-start 2 \
  "security enclave file '$KS/enclaves/agent-3/cert.pem': certificate revoked: the keystore's revocation list '$KS/enclaves/agent-3/identity_crl.pem' lists its serial $SERIAL3" \
  "$BIN/flock-agent" --id 3 --security "$KS/enclaves/agent-3" "${P[@]}"

# (b) The swarm, with the new CRL; agent 3 with its enclave of before the revoke.
mkdir -p "$RUN/logs" "$RUN/status"
start() {  # start NAME BINARY ARGS...: in the background, output to run/logs/NAME.log
  local name="$1" bin="$2"
  shift 2
  "$BIN/$bin" "$@" > "$RUN/logs/$name.log" 2>&1 &
  PIDS+=($!)
}
# 1 s apart, as flock-swarm --secure starts them (docs/security.md, "Limits").
start sim flock-sim --vehicles 3 --seed 1 --status-file "$RUN/status/sim.json" --security "$KS/enclaves/sim" "${P[@]}"
sleep 1
start leader flock-leader --id 1 --status-file "$RUN/status/leader.json" --security "$KS/enclaves/leader" "${P[@]}"
sleep 1
start agent-2 flock-agent --id 2 --status-file "$RUN/status/agent-2.json" --security "$KS/enclaves/agent-2" "${P[@]}"
sleep 1
start agent-3 flock-agent --id 3 --status-file "$RUN/status/agent-3.json" --security "$OLD3" "${P[@]}"
AGENT3=${PIDS[-1]}
sleep 1
"$BIN/flock-swarm" --attach --vehicles 2 --duration 25 --out "$RUN" --no-plot --security "$KS/enclaves/monitor" "${P[@]}" \
  > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
wait_for "'START' in out('swarm.out')" 40 "the monitor saw the leader and agent 2 and sent START"
wait_flocking leader agent-2 20

# The revoked identity reads nothing, even with its old CRL, which admits everyone else.
"$BIN/flock-ctl" echo state --duration 4 --security "$OLD3" "${P[@]}" > "$WORK/revoked-echo.txt" 2>&1 || true
[ "$(grep -c "^state id" "$WORK/revoked-echo.txt" || true)" -eq 0 ] || fail "the revoked identity read states"
echo "ok:   the revoked identity reads 0 states"
# Re-keying: the same name, a new certificate; the running swarm (CRL loaded) admits it.
K enclave "$KS" agent-3 agent --id 3
SERIAL3_NEW="$(serial "$KS/enclaves/agent-3/cert.pem")"
[ "$SERIAL3_NEW" != "$SERIAL3" ] || fail "the re-keyed certificate kept the revoked serial"
[ "$(crl_serials "$KS/enclaves/agent-3/identity_crl.pem")" = "$SERIAL3" ] || fail "the re-keyed enclave's CRL lost the revoked serial"
"$BIN/flock-ctl" echo state --count 10 --duration 10 --security "$KS/enclaves/agent-3" "${P[@]}" > "$WORK/rekeyed-echo.txt" 2>&1 || true
[ "$(grep -c "^state id" "$WORK/rekeyed-echo.txt" || true)" -ge 10 ] ||
  fail "the re-keyed agent 3 read $(grep -c "^state id" "$WORK/rekeyed-echo.txt" || true) states (want 10)"
echo "ok:   re-keyed agent 3 (serial $SERIAL3_NEW) is admitted: it reads the swarm's states"

wait_rewritten leader agent-2 agent-3 sim
kill -0 "$AGENT3" 2> /dev/null || fail "the revoked agent 3 (old CRL) did not keep running: it has to, to be refused"
check '"security: enclave" in log("agent-3")' "the revoked agent 3 started with its enclave of before the revoke"
check 'st("agent-3")["others_alive"] == 0' "the revoked agent 3 sees nobody"
check 'st("leader")["others_alive"] == 1 and st("agent-2")["others_alive"] == 1' \
  "the leader and agent 2 see each other and not vehicle 3"
check 'st("sim")["vehicle_2_commands"] > 0 and st("sim")["vehicle_3_commands"] == 0' \
  "the sim flies vehicle 2's commands and gets none for vehicle 3"
for n in sim leader agent-2; do
  check "'refused participant' in log('$n')" "$n refused the revoked participant (logged)"
done
check "'refused participant' in out('swarm.out')" "the monitor refused the revoked participant (logged)"
wait "$SWARM" || fail "flock-swarm --attach exited $?"
check 'any(r["id"] == "3" for r in rows()) and all(r["mode"] == "LOST" for r in rows() if r["id"] == "3")' \
  "the monitor recorded vehicle 3 (the sim's pose) as LOST throughout: it never got a state of vehicle 3"
check 'any(r["id"] == "2" and r["mode"] == "FLOCKING" for r in rows())' "and vehicle 2's states, FLOCKING"
check 's["unsafe_steps"] == 0' "no unsafe step"
