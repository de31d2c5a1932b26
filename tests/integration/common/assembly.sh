# Sourced by tests/integration/dds/lib.sh and tests/integration/lab/lib.sh: helpers built on their
# wait_for (a bounded wait on an expression over the status files: st(NAME) = status/NAME.json).

# wait_assembled NAME... TIMEOUT_S: waits until the status file of every vehicle NAME (leader,
# agent-N) lists every other NAME's participant (flock-leader, flock-agent-N) as an authorised DDS
# peer, and no peer pending (a secure handshake that stalled is healed by a participant re-created;
# docs/security.md). Started by hand, a secure swarm must be assembled before a test's mission.
wait_assembled() {
  local timeout_s="${*: -1}" names
  names=$(printf "'%s'," "${@:1:$#-1}")
  wait_for "all(all(any(p['name'] == ('flock-leader' if m == 'leader' else 'flock-' + m) and p['state'] == 'authorised' for p in st(n).get('dds_peers', [])) for m in ($names) if m != n) and st(n).get('dds_peers_pending', 1) == 0 for n in ($names))" \
    "$timeout_s" "every vehicle authenticated with every other, no DDS peer pending: ${*:1:$#-1}"
}
