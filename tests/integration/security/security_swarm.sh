#!/usr/bin/env bash
# A secure 7-vehicle swarm (flock-swarm --secure: a keystore, an enclave per process, every process
# started at once) flocks as the plain one does (dds_swarm_forms), every agent authenticates every
# other (a stalled handshake is healed by a re-created participant, docs/security.md), the id binding
# drops no legitimate sample, and (as root) a capture of the domain's traffic shows no endpoint
# announcement in the clear: discovery and data are encrypted (docs/security.md).
source "$(dirname "$0")/../dds/lib.sh"
DOM=$((145 + DOMAIN_SHIFT))
if [ "$(id -u)" -eq 0 ]; then
  python3 "$SRC/tests/interop/scan_rtps.py" --domain "$DOM" --out "$WORK/scan.json" > "$WORK/scan.log" 2>&1 &
  SCAN=$!
  PIDS+=($SCAN)
fi
"$BIN/flock-swarm" --secure --keystore "$WORK/keystore" --vehicles 7 --preset paper-tuned --duration 40 \
  --out "$WORK/run" --domain "$DOM" --swarm it-sec --dds-profile udp_only --no-plot --log-level info \
  > "$WORK/swarm.out" 2>&1 || fail "flock-swarm exited $?"
# Safety first, whatever authenticated.
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["d_min_m"] >= 0.24' "d_min >= 0.24 m"
check 'sup["unexpected_exits"] == 0' "no process died"
check 's["formation_time_s"] is not None' "the secure flock forms"
check 's["order_mean"] >= 0.95' "order after formation >= 0.95"
check 's["vehicles"] == 7' "all 7 vehicles observed"
check 'all(st(n)["others_alive"] == 6 for n in ["leader"] + ["agent-%d" % i for i in range(2, 8)])' \
  "every vehicle sees the 6 others (every pair authenticated)"
check 's["samples_rejected"] == 0 and all(st("agent-%d" % i)["rejected_not-owner"] == 0 for i in range(2, 8))' \
  "the id binding dropped no legitimate sample"
check 'all("security: enclave" in log(n) for n in ["sim", "leader", "agent-2", "agent-7"])' "every process ran with its enclave"
check 'oct(os.stat(os.path.join(os.path.dirname(run), "keystore/enclaves/agent-3/key.pem")).st_mode & 0o777) == "0o600"' \
  "private keys are 0600"
if [ -n "${SCAN:-}" ]; then
  kill "$SCAN"; wait "$SCAN" 2>/dev/null || true
  python3 - "$WORK/scan.json" <<'PY' || fail "endpoint announcements were readable on the wire"
import json, sys
r = json.load(open(sys.argv[1]))
parts = r["participants"].values()
clear = [t for p in parts for t in p["topics"]]
print(f"scan: {r['datagrams']} datagrams, {len(r['participants'])} participants, {len(clear)} topic names in the clear")
sys.exit(0 if r["datagrams"] > 100 and not clear and sum(p["announcements"] for p in parts) == 0 else 1)
PY
  echo "ok:   no endpoint announcement (topic or type name) in the clear"
else
  echo "skip: the wire capture needs root"
fi
# A normal secure run logs no error (a healed handshake stall logs warnings only).
assert_no_error_lines "$WORK/run/logs" "$WORK/swarm.out"
