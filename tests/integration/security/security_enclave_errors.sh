#!/usr/bin/env bash
# Start-up errors of the security options, each a clear message naming the problem:
# --require-security without an enclave (exit 2), a missing enclave file, a certificate of another
# CA, an expired certificate, a key that is not the certificate's, a governance signed by another
# permissions CA, a revocation list of another CA or none at all (a revoked certificate:
# security_revoke.sh), an agent started with another vehicle's enclave, --ros2-names with --security,
# and keystore.sh's own bad arguments (exit 2).
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((147 + DOMAIN_SHIFT))
D=(--domain "$DOM" --swarm it-secerr --dds-profile udp_only)
KS="$WORK/ks"
OTHER="$WORK/other"
K() { bash "$SRC/scripts/keystore.sh" "$@" > /dev/null; }
K create "$KS"
K enclave "$KS" agent-3 agent --id 3
K enclave "$KS" op operator
K create "$OTHER"
K enclave "$OTHER" agent-3 agent --id 3

bad_copy() {  # bad_copy NAME: a copy of agent-3's enclave to break
  rm -rf "$WORK/$1"
  cp -r "$KS/enclaves/agent-3" "$WORK/$1"
  echo "$WORK/$1"
}

expect require-agent 2 "--require-security is set but no enclave is given" \
  "$BIN/flock-agent" --id 3 --require-security "${D[@]}"
expect require-env-ctl 2 "--require-security is set but no enclave is given" \
  env FLOCK_REQUIRE_SECURITY=1 "$BIN/flock-ctl" status "${D[@]}"
expect require-swarm 2 "--require-security is set but no enclave is given" \
  "$BIN/flock-swarm" --vehicles 2 --duration 1 --out "$WORK/run-req" --require-security "${D[@]}"

E=$(bad_copy missing); rm "$E/permissions.p7s"
expect missing-file 2 "$E/permissions.p7s': missing" "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
expect no-folder 2 "is not a folder" "$BIN/flock-agent" --id 3 --security "$WORK/nowhere" "${D[@]}"
E=$(bad_copy other-ca); cp "$OTHER/enclaves/agent-3/cert.pem" "$OTHER/enclaves/agent-3/key.pem" "$E/"
expect other-ca 2 "$E/cert.pem': not signed by this keystore's identity CA" \
  "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
E=$(bad_copy wrong-key); cp "$KS/enclaves/op/key.pem" "$E/key.pem"
expect wrong-key 2 "$E/key.pem': not the key of cert.pem" "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
E=$(bad_copy junk-key); echo junk > "$E/key.pem"
expect junk-key 2 "$E/key.pem': not a PEM private key" "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
E=$(bad_copy other-gov); cp "$OTHER/enclaves/agent-3/governance.p7s" "$E/"
expect other-governance 2 "$E/governance.p7s': its signature does not verify against the permissions CA" \
  "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
E=$(bad_copy expired)
openssl req -new -key "$E/key.pem" -subj "/CN=agent-3/OU=agent 3/O=flock" -out "$WORK/expired.csr" 2> /dev/null
openssl x509 -req -in "$WORK/expired.csr" -CA "$KS/public/identity_ca.cert.pem" -CAkey "$KS/private/identity_ca.key.pem" \
  -set_serial 7 -days -1 -out "$E/cert.pem" 2> /dev/null
expect expired 2 "$E/cert.pem': certificate has expired" "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
E=$(bad_copy other-crl); cp "$OTHER/enclaves/agent-3/identity_crl.pem" "$E/"
expect other-crl 2 "$E/identity_crl.pem': " "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
grep -qi "crl" "$WORK/other-crl.txt" || fail "other-crl: the message does not say what is wrong with the CRL"
E=$(bad_copy junk-crl); echo junk > "$E/identity_crl.pem"
expect junk-crl 2 "$E/identity_crl.pem': not a PEM certificate revocation list" \
  "$BIN/flock-agent" --id 3 --security "$E" "${D[@]}"
expect wrong-vehicle 2 "this process flies vehicle 4 but the enclave '$KS/enclaves/agent-3' is vehicle 3's" \
  "$BIN/flock-agent" --id 4 --security "$KS/enclaves/agent-3" "${D[@]}"
expect operator-as-agent 2 "is no vehicle's" "$BIN/flock-agent" --id 3 --security "$KS/enclaves/op" "${D[@]}"
expect ros2-names 2 "--security with --ros2-names is not supported" \
  "$BIN/flock-ctl" status --ros2-names --swarm it_secerr --domain "$DOM" --security "$KS/enclaves/op"
expect swarm-secure-security 2 "--secure makes a keystore" \
  "$BIN/flock-swarm" --secure --security "$KS/enclaves/op" --vehicles 2 --duration 1 --out "$WORK/run-ss" "${D[@]}"

expect keystore-no-id 2 "role agent needs --id N" bash "$SRC/scripts/keystore.sh" enclave "$KS" a agent
expect keystore-bad-role 2 "unknown role 'pilot'" bash "$SRC/scripts/keystore.sh" enclave "$KS" a pilot
expect keystore-bad-id 2 "--id '300' must be a vehicle id in 1..254" bash "$SRC/scripts/keystore.sh" enclave "$KS" a agent --id 300
expect keystore-not-a-keystore 2 "is not a keystore" bash "$SRC/scripts/keystore.sh" enclave "$WORK/nowhere" a operator
expect keystore-twice 2 "already holds a keystore" bash "$SRC/scripts/keystore.sh" create "$KS"
[ "$(stat -c %a "$KS/enclaves/agent-3/key.pem")" = 600 ] && [ "$(stat -c %a "$KS/private/identity_ca.key.pem")" = 600 ] ||
  fail "private keys are not 0600"
echo "ok:   private keys are 0600"
for f in cert.pem key.pem governance.p7s permissions.p7s identity_ca.cert.pem permissions_ca.cert.pem identity_crl.pem; do
  [ -f "$KS/enclaves/agent-3/$f" ] || fail "the enclave has no $f (SROS2 layout)"
done
echo "ok:   the enclave has the SROS2 files"
