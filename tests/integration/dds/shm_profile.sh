#!/usr/bin/env bash
# The `shm` participant profile (one host, Fast DDS only): a 5-vehicle swarm flies on shared memory
# alone. While it flocks, no process of the swarm holds a UDP socket (the profile has no UDP
# transport: each sample is delivered once, not over SHM and UDP both), flock-ctl with the same
# profile reads every vehicle's state, and the flock forms safely.
source "$(dirname "$0")/lib.sh"
D=$((124 + DOMAIN_SHIFT))
N=5
"$BIN/flock-swarm" --vehicles $N --preset paper-tuned --duration 30 --out "$WORK/run" --domain $D \
  --swarm it-shm --dds-profile shm --no-plot --log-level warn > "$WORK/swarm.out" 2>&1 &
SWARM=$!
PIDS+=($SWARM)
wait_flocking leader agent-2 agent-3 agent-4 agent-5 60
# Every process under flock-swarm, and the UDP sockets any of them holds (socket inodes of its
# fds against /proc/net/udp and udp6, which list every UDP socket of this network namespace).
python3 - "$SWARM" $((N + 1)) <<'PY' > "$WORK/udp.txt" || fail "a swarm process holds a UDP socket: $(cat "$WORK/udp.txt")"
import os, sys
parent, expected = sys.argv[1], int(sys.argv[2])
kids = []
for p in os.listdir("/proc"):
    if not p.isdigit(): continue
    try: rest = open(f"/proc/{p}/stat").read().rsplit(")", 1)[1].split()
    except OSError: continue
    if rest[1] == parent: kids.append(p)
assert len(kids) == expected, f"expected {expected} children of flock-swarm, saw {kids}"
udp = set()
for f in ("/proc/net/udp", "/proc/net/udp6"):
    for line in open(f).read().splitlines()[1:]:
        udp.add(line.split()[9])
bad = []
for p in [parent] + kids:
    for fd in os.listdir(f"/proc/{p}/fd"):
        try: target = os.readlink(f"/proc/{p}/fd/{fd}")
        except OSError: continue
        if target.startswith("socket:[") and target[8:-1] in udp:
            bad.append(f"{open(f'/proc/{p}/cmdline').read().split(chr(0))[0]} (pid {p}) fd {fd}")
print("\n".join(bad) if bad else f"no UDP socket in {len(kids) + 1} processes")
sys.exit(1 if bad else 0)
PY
cat "$WORK/udp.txt"
"$BIN/flock-ctl" echo state --domain $D --swarm it-shm --dds-profile shm --count 20 --duration 10 \
  > "$WORK/echo.out" 2>&1 || fail "flock-ctl echo state with the shm profile: $(tail -3 "$WORK/echo.out")"
for id in 1 2 3 4 5; do
  grep -q "^state id $id " "$WORK/echo.out" || fail "flock-ctl (shm) read no state of vehicle $id: $(head -3 "$WORK/echo.out")"
done
wait $SWARM || fail "flock-swarm exited $?"
check 's["formation_time_s"] is not None' "the flock forms on shared memory alone"
check 's["d_min_m"] >= 0.24' "d_min >= 0.24 m"
check 's["unsafe_steps"] == 0' "no unsafe step"
check 's["vehicles"] == 5' "all 5 vehicles observed"
check 'sup["unexpected_exits"] == 0' "no process died"
echo "PASS"
