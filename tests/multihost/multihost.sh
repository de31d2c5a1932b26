#!/usr/bin/env bash
# Multi-host DDS test: three "hosts" (network namespaces) joined by veth pairs to a bridge in a
# fourth namespace, UDP-only transport (no shared memory: namespaces share /dev/shm, so SHM would
# carry data past a cut link), agents spread over the hosts:
#   host 1: flock-sim, flock-leader, agent 2, the monitor (flock-swarm --attach)
#   host 2: agents 3, 4          host 3: agents 5, 6
# MODE multicast: SPDP multicast discovery; MODE discovery-server: a Fast DDS Discovery Server
# (`fastdds discovery`, i.e. fast-discovery-server from fastdds-tools) on host 1; MODE secure:
# multicast discovery with DDS-Security (every process its own enclave of one keystore,
# docs/security.md) and a fourth host on the same bridge, an intruder without a certificate: it
# reads no state, and its HOLD and e-stop change nothing, while the swarm's operator certificate
# on that same host reads every vehicle (so the intruder's network does reach the swarm). A stalled
# secure handshake is healed by the processes (docs/security.md): the monitor waits for every
# vehicle before START.
# After the swarm flies, host 3's link is cut: its agents lose their poses, hover and land, while
# the others keep flocking safely. Needs root; exits 77 (skipped) otherwise. The namespaces are
# always deleted (trap).
set -euo pipefail
MODE="${1:?usage: $0 multicast|discovery-server|secure BIN_DIR WORK_DIR}"
BIN="${2:?}"
WORK="${3:?}"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
[ "$(id -u)" -eq 0 ] || { echo "multihost test needs root: skipped"; exit 77; }
command -v ip > /dev/null || { echo "no iproute2: skipped"; exit 77; }

TAG="fm$$"
BR="${TAG}-br"
HOSTS=("${TAG}-h1" "${TAG}-h2" "${TAG}-h3")
[ "$MODE" != secure ] || HOSTS+=("${TAG}-h4")  # the intruder
PIDS=()
ns_pids() { for ns in "${HOSTS[@]}" "$BR"; do ip netns pids "$ns" 2> /dev/null || true; done; }
cleanup() {
  # Everything this test started runs inside its namespaces: stop exactly those processes, give
  # them up to 5 s (polled every 0.1 s) and SIGKILL any left.
  local p end=$((SECONDS + 5))
  for p in "${PIDS[@]:-}" $(ns_pids); do [ -n "$p" ] && kill "$p" 2> /dev/null || true; done
  while [ -n "$(ns_pids)" ] && [ $SECONDS -lt $end ]; do sleep 0.1; done
  [ -z "$(ns_pids)" ] || echo "cleanup: still running 5 s after SIGTERM, killed: $(ns_pids | tr '\n' ' ')" >&2
  for p in "${PIDS[@]:-}" $(ns_pids); do [ -n "$p" ] && kill -9 "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  for ns in "${HOSTS[@]}" "$BR"; do ip netns del "$ns" 2> /dev/null || true; done
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# wait_until TIMEOUT_S MESSAGE COMMAND...: runs COMMAND every 0.2 s (the poll period of this
# bounded wait) until it succeeds; after TIMEOUT_S fails with MESSAGE.
wait_until() {
  local end=$((SECONDS + $1)) msg="$2"
  shift 2
  echo "wait: $msg (up to $((end - SECONDS)) s)"
  until "$@"; do [ $SECONDS -lt $end ] || fail "$msg (waited for: $*)"; sleep 0.2; done
}
# flocking NAME...: every status/NAME.json shows FLOCKING.
flocking() {
  python3 - "$WORK/run/status" "$@" 2> /dev/null <<'PY'
import json, os, sys
d = sys.argv[1]
sys.exit(0 if all(json.load(open(os.path.join(d, n + ".json"))).get("mode") == "FLOCKING" for n in sys.argv[2:]) else 1)
PY
}

rm -rf "$WORK"
mkdir -p "$WORK/run/status" "$WORK/run/logs"

ip netns add "$BR"
ip -n "$BR" link add br0 type bridge
ip -n "$BR" link set br0 up
ip -n "$BR" link set lo up
for i in $(seq 1 ${#HOSTS[@]}); do
  ns="${HOSTS[$((i - 1))]}"
  ip netns add "$ns"
  ip link add "${TAG}h$i" type veth peer name "${TAG}b$i"
  ip link set "${TAG}h$i" netns "$ns"
  ip link set "${TAG}b$i" netns "$BR"
  ip -n "$BR" link set "${TAG}b$i" master br0 up
  ip -n "$ns" link set lo up
  ip -n "$ns" link set "${TAG}h$i" name eth0
  ip -n "$ns" addr add "10.77.0.1$i/24" dev eth0
  ip -n "$ns" link set eth0 up multicast on
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
done

PROFILES="$SRC/config/dds/flock_profiles.xml"
PROFILE=udp_only
if [ "$MODE" = "discovery-server" ]; then
  PROFILE=udp_only_discovery_client
  PROFILES="$WORK/profiles.xml"
  sed 's#<address>127.0.0.1</address><port>11811</port>#<address>10.77.0.11</address><port>11811</port>#' \
    "$SRC/config/dds/flock_profiles.xml" > "$PROFILES"
  # fast-discovery-server is what `fastdds discovery` runs (fastdds-tools); started directly so
  # that its pid is the server's.
  ip netns exec "${HOSTS[0]}" fast-discovery-server -i 0 -l 10.77.0.11 -p 11811 > "$WORK/run/logs/discovery-server.log" 2>&1 &
  PIDS+=($!)
  wait_until 10 "the discovery server listens on UDP port 11811 in host 1" \
    sh -c "ip netns exec '${HOSTS[0]}' ss -Hlun | grep -q ':11811 '"
elif [ "$MODE" = secure ]; then
  KS="$WORK/keystore"
  ks() { bash "$SRC/scripts/keystore.sh" "$@" > /dev/null; }
  ks create "$KS"
  ks enclave "$KS" sim sim
  ks enclave "$KS" leader leader --id 1
  for id in 2 3 4 5 6; do ks enclave "$KS" "agent-$id" agent --id "$id"; done
  ks enclave "$KS" monitor operator
elif [ "$MODE" != "multicast" ]; then
  fail "MODE is multicast, discovery-server or secure"
fi
COMMON=(--domain $((120 + ${FLOCK_TEST_DOMAIN_SHIFT:-0})) --swarm multihost --dds-profile "$PROFILE" --dds-profiles-file "$PROFILES" --preset paper-tuned --log-level info)
on() { local h=$1; shift; exec ip netns exec "${HOSTS[$((h - 1))]}" "$@"; }
# enclave NAME: with MODE secure, the flags of NAME's enclave (and nothing without its enclave).
enclave() { [ "$MODE" != secure ] || echo --security "$KS/enclaves/$1" --require-security; }
start() {  # start HOST NAME CMD...
  local h=$1 name=$2; shift 2
  # shellcheck disable=SC2046
  ( on "$h" "$@" "${COMMON[@]}" $(enclave "$name") > "$WORK/run/logs/$name.log" 2>&1 ) &
  PIDS+=($!)
  # Secure participants start 1 s apart, as flock-swarm --secure starts them (fewer handshakes at once).
  [ "$MODE" != secure ] || sleep 1
}
start 1 sim "$BIN/flock-sim" --vehicles 6 --status-file "$WORK/run/status/sim.json"
start 1 leader "$BIN/flock-leader" --status-file "$WORK/run/status/leader.json"
start 1 agent-2 "$BIN/flock-agent" --id 2 --status-file "$WORK/run/status/agent-2.json"
for id in 3 4; do start 2 "agent-$id" "$BIN/flock-agent" --id "$id" --status-file "$WORK/run/status/agent-$id.json"; done
for id in 5 6; do start 3 "agent-$id" "$BIN/flock-agent" --id "$id" --status-file "$WORK/run/status/agent-$id.json"; done
# shellcheck disable=SC2046
( on 1 "$BIN/flock-swarm" --attach --vehicles 6 --duration 40 --start-timeout-s 60 --out "$WORK/run" --no-plot \
  "${COMMON[@]}" $(enclave monitor) > "$WORK/swarm.out" 2>&1 ) &
MON=$!
PIDS+=($MON)
wait_until 80 "the monitor saw every vehicle and sent START" grep -q "START" "$WORK/swarm.out"
grep -q "6 vehicles up" "$WORK/swarm.out" || fail "not every vehicle was discovered across the hosts: $(cat "$WORK/swarm.out")"
# The cut must meet a flocking swarm (every agent and the leader FLOCKING) 25 s into the mission
# (the monitor's progress line t=25.0 s): the flock has formed and travels.
wait_until 20 "every vehicle flocks" flocking leader agent-2 agent-3 agent-4 agent-5 agent-6
if [ "$MODE" = secure ]; then
  # The intruder on host 4: same bridge, domain, swarm and profile, no certificate.
  intruder() { ip netns exec "${HOSTS[3]}" timeout -k 5 30 "$BIN/flock-ctl" "$@" "${COMMON[@]}"; }
  states() { grep -c "^state id" "$1" || true; }
  intruder echo state --duration 4 > "$WORK/intruder-echo.txt" 2>&1 || true
  [ "$(states "$WORK/intruder-echo.txt")" -eq 0 ] || fail "the intruder host read $(states "$WORK/intruder-echo.txt") states"
  echo "ok:   the intruder host without a certificate read 0 states"
  intruder hold --wait-s 2 --result-wait-s 2 > "$WORK/intruder-hold.txt" 2>&1 || true
  intruder estop --wait-s 2 --result-wait-s 2 > "$WORK/intruder-estop.txt" 2>&1 || true
  # Positive control: the operator certificate on the same host reads the swarm.
  intruder echo state --count 20 --duration 10 --security "$KS/enclaves/monitor" > "$WORK/operator-echo.txt" 2>&1 || true
  [ "$(states "$WORK/operator-echo.txt")" -ge 20 ] \
    || fail "the swarm's operator certificate on host 4 read $(states "$WORK/operator-echo.txt") states: the intruder check proves nothing"
  echo "ok:   the operator certificate on the intruder's host reads the states ($(states "$WORK/operator-echo.txt"))"
  flocking leader agent-2 agent-3 agent-4 agent-5 agent-6 || fail "the intruder's HOLD or e-stop reached a vehicle"
  echo "ok:   the intruder's HOLD and e-stop changed nothing: every vehicle still flocks"
fi
mission_t() { awk -v t="$1" '/^t= *[0-9.]+ s/ { sub(/^t= */, ""); if ($1 + 0 >= t) ok = 1 } END { exit !ok }' "$WORK/swarm.out"; }
wait_until 40 "the mission reached t = 25 s" mission_t 25
echo "cutting host 3's link"
CUT_T=$(date +%s.%N)
ip -n "$BR" link set "${TAG}b3" down
wait "$MON" || fail "monitor exited $?"

python3 - "$WORK/run" "$CUT_T" <<'PY'
import json, os, sys
run, cut = sys.argv[1], float(sys.argv[2])
def st(n): return json.load(open(os.path.join(run, "status", n + ".json")))
s = json.load(open(os.path.join(run, "summary.json")))
ok = True
def check(c, msg):
    global ok
    print(("ok:   " if c else "FAIL: ") + msg)
    ok = ok and c
for i in (5, 6):
    ev = [e for e in st("agent-%d" % i)["events"] if e["t_s"] > cut]
    texts = [e["text"] for e in ev]
    check(any("HOLD (pose-lost)" in t for t in texts), "agent %d (cut host) held" % i)
    check(any("LANDING (pose-lost)" in t for t in texts), "agent %d (cut host) landed" % i)
for i in (2, 3, 4):
    check(st("agent-%d" % i)["mode"] == "FLOCKING", "agent %d (connected) still flocks" % i)
check(st("leader")["mode"] == "FLOCKING", "the leader still flies its path")
check(s["d_min_m"] >= 0.24 and s["unsafe_steps"] == 0, "safe throughout (d_min %.3f m, unsafe %d)" % (s["d_min_m"], s["unsafe_steps"]))
check(s["vehicles"] == 6, "the monitor saw all 6 vehicles across the hosts")
sys.exit(0 if ok else 1)
PY
