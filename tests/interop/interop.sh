#!/usr/bin/env bash
# Interop test: a flock swarm (flock-swarm: sim, leader, agents, monitor; Fast DDS 2.9) and
# flock-cyclone-peer (Eclipse Cyclone DDS, types from idlc) on one DDS domain. The peer reads
# state, pose and metrics and checks them, then sends HOLD to one vehicle and START again, which
# must be obeyed (cyclone_peer.c). Meanwhile scan_rtps.py captures the domain's discovery traffic:
# the test fails if any Fast DDS participant's endpoint announcement carries type information.
#   NAMES   plain | ros2 (the swarm runs with --ros2-names; the peer is flock-cyclone-peer-ros2)
#   PROFILE loopback (SHM + UDP on 127.0.0.1, the default) | udp_only (UDP with multicast
#           discovery, in a network namespace this test creates: only its own lo and a veth
#           pair whose both ends it holds, so nothing leaves the host)
# Needs root (raw socket, namespace): exits 77 (skipped) otherwise.
set -euo pipefail
NAMES="${1:?usage: $0 plain|ros2 loopback|udp_only DOMAIN BIN_DIR PEER_DIR WORK_DIR}"
PROFILE="${2:?}"
DOMAIN=$(( ${3:?} + ${FLOCK_TEST_DOMAIN_SHIFT:-0} ))
BIN="${4:?}"
PEER_DIR="${5:?}"
WORK="${6:?}"
HERE="$(cd "$(dirname "$0")" && pwd)"
VEHICLES=4
HOLD_ID=3
[ "$(id -u)" -eq 0 ] || { echo "interop test needs root (raw socket for the discovery scan): skipped"; exit 77; }
case "$NAMES" in
  plain) PEER="$PEER_DIR/flock-cyclone-peer"; SWARM=it-interop; NAME_ARGS=(); TOPIC_PREFIX=""; TYPE_PREFIX="flock::msg::" ;;
  ros2) PEER="$PEER_DIR/flock-cyclone-peer-ros2"; SWARM=it_interop; NAME_ARGS=(--ros2-names)
        TOPIC_PREFIX="rt/$SWARM/"; TYPE_PREFIX="flock_msgs::msg::dds_::" ;;
  *) echo "FAIL: NAMES '$NAMES' is plain or ros2" >&2; exit 2 ;;
esac

rm -rf "$WORK"
mkdir -p "$WORK"
NS=""
PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2> /dev/null || true; done
  local end=$((SECONDS + 5))
  for p in "${PIDS[@]:-}"; do
    [ -n "$p" ] || continue
    while kill -0 "$p" 2> /dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    kill -0 "$p" 2> /dev/null && { echo "cleanup: pid $p still running 5 s after SIGTERM: killed" >&2; kill -9 "$p" 2> /dev/null || true; }
  done
  if [ -n "$NS" ]; then
    for p in $(ip netns pids "$NS" 2> /dev/null); do kill -9 "$p" 2> /dev/null || true; done
    ip netns del "$NS" 2> /dev/null || true
  fi
  wait 2> /dev/null || true
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

RUN=()
case "$PROFILE" in
  loopback)
    CAPTURE_IF=lo
    # Discovery by unicast on 127.0.0.1 only, like the swarm's loopback profile: well-known ports
    # (participant index) so that the Fast DDS nodes' initial peers reach it, and it reaches them.
    CYCLONE_NET='<General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
      <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
        <Peers><Peer address="127.0.0.1"/></Peers></Discovery>' ;;
  udp_only)
    NS="fi$$-interop"
    ip netns add "$NS"
    ip -n "$NS" link set lo up
    # One "LAN" interface: a veth pair with both ends in the namespace (v1 only gives v0 a
    # carrier); multicast sent on v0 loops back to this host's sockets.
    ip -n "$NS" link add v0 type veth peer name v1
    ip -n "$NS" addr add 10.78.0.1/24 dev v0
    ip -n "$NS" link set v1 up
    ip -n "$NS" link set v0 up multicast on
    ip -n "$NS" route add 224.0.0.0/4 dev v0
    RUN=(ip netns exec "$NS")
    CAPTURE_IF=""  # every interface of the namespace
    CYCLONE_NET='<General><Interfaces><NetworkInterface name="v0"/></Interfaces></General>' ;;
  *) fail "PROFILE '$PROFILE' is loopback or udp_only" ;;
esac
cat > "$WORK/cyclone.xml" <<EOF
<CycloneDDS><Domain Id="any">$CYCLONE_NET
  <Tracing><Verbosity>warning</Verbosity><OutputFile>$WORK/cyclone.log</OutputFile></Tracing>
</Domain></CycloneDDS>
EOF

"${RUN[@]}" python3 "$HERE/scan_rtps.py" --domain "$DOMAIN" --out "$WORK/scan.json" --ready "$WORK/scan.ready" \
  ${CAPTURE_IF:+--interface "$CAPTURE_IF"} > "$WORK/scan.log" 2>&1 &
SCAN_PID=$!
PIDS+=($SCAN_PID)
for _ in $(seq 50); do [ -f "$WORK/scan.ready" ] && break; sleep 0.1; done
[ -f "$WORK/scan.ready" ] || fail "the discovery scan did not start: $(cat "$WORK/scan.log")"

"${RUN[@]}" "$BIN/flock-swarm" --vehicles $VEHICLES --preset paper-tuned --duration 40 --out "$WORK/run" \
  --domain "$DOMAIN" --swarm "$SWARM" --dds-profile "$PROFILE" "${NAME_ARGS[@]}" --no-plot --log-level warn \
  > "$WORK/swarm.log" 2>&1 &
PIDS+=($!)

echo "interop: $NAMES names, $PROFILE profile, domain $DOMAIN, swarm $SWARM, $VEHICLES vehicles"
set +e
"${RUN[@]}" env CYCLONEDDS_URI="file://$WORK/cyclone.xml" "$PEER" --domain "$DOMAIN" --swarm "$SWARM" \
  --vehicles $VEHICLES --hold-id $HOLD_ID --timeout-s 30 > "$WORK/peer.out" 2>&1
peer_rc=$?
set -e
cat "$WORK/peer.out"
kill "$SCAN_PID"
wait "$SCAN_PID" 2> /dev/null || true
[ -f "$WORK/scan.json" ] || fail "the discovery scan wrote nothing: $(cat "$WORK/scan.log")"
expect="flock-sim,flock-leader,flock-swarm"
for id in $(seq 2 $VEHICLES); do expect+=",flock-agent-$id"; done
set +e
python3 "$HERE/scan_rtps.py" --check "$WORK/scan.json" --expect "$expect" --topic-prefix "$TOPIC_PREFIX" \
  --type-prefix "$TYPE_PREFIX"
scan_rc=$?
set -e
[ $peer_rc -eq 0 ] || { echo "--- swarm log (tail)"; tail -n 20 "$WORK/swarm.log"; fail "flock-cyclone-peer exited $peer_rc"; }
[ $scan_rc -eq 0 ] || fail "type information (or unexpected names) in the swarm's discovery traffic"
echo "PASS: interop $NAMES/$PROFILE"
