#!/usr/bin/env bash
# The compose swarm in real containers (docs/docker.md). Exit 77 (skipped) where no Docker engine
# or no Compose tool is reachable.
#   docker.sh image  WORK   builds the base and the image (scripts/docker-image.sh; cached on a
#                           second run) and checks it: non-root user, the five processes, their data
#   docker.sh multicast WORK  the README's quick start: docker/compose.yaml (7 vehicles, multicast
#                           discovery) flies 30 s; the monitor's summary and plots
#   docker.sh swarm  WORK   docker/compose.yaml with the Discovery Server (7 vehicles): the flock
#                           forms; one agent's container is disconnected from the network (it holds,
#                           then lands; the others fly on and keep their distance), reconnected
#                           (takeoff + start: it rejoins); the leader's container is killed (the
#                           followers hold) and started again (they resume); `compose down`
#                           mid-run: every container exits 0 within its grace period and the run
#                           folder is complete. Safety from the monitor's summary: 0 unsafe steps.
#   docker.sh split  WORK   one swarm over two compose projects ("hosts") on two Docker networks,
#                           discovered through a Discovery Server container on both networks
# Every compose project, container and network is named after this run and removed on exit.
set -euo pipefail
CASE="${1:?usage: $0 image|multicast|swarm|split WORK}"
WORK="${2:?usage: $0 image|multicast|swarm|split WORK}"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok:   $*"; }
command -v docker > /dev/null || skip "no docker client"
docker info > /dev/null 2>&1 || skip "no Docker engine reachable (docker info failed)"
if docker compose version > /dev/null 2>&1; then COMPOSE=(docker compose)
elif command -v docker-compose > /dev/null; then COMPOSE=(docker-compose)
else skip "neither 'docker compose' nor 'docker-compose' is installed"
fi
rm -rf "$WORK"
mkdir -p "$WORK"
T0=$SECONDS
elapsed() { echo "$((SECONDS - T0)) s"; }

# The image (cached): the base from debootstrap once per machine, then seconds.
"$SRC/scripts/docker-image.sh" 2>&1 | sed 's/^/  /'
IMAGE=flock:latest
[ "$CASE" != image ] || {
  user=$(docker image inspect -f '{{.Config.User}}' "$IMAGE")
  [ "$user" = flock ] || fail "the image's user is '$user', not flock"
  ok "the image runs as the unprivileged user flock"
  out=$(docker run --rm "$IMAGE" sh -c 'id -u; echo $(ls /opt/flock/bin); echo $(ls /opt/flock/share/flock); flock-swarm --help > /dev/null && echo help-ok')
  echo "$out" | sed 's/^/  /'
  [ "$(echo "$out" | sed -n 1p)" != 0 ] || fail "a container runs as root"
  for b in flock-agent flock-ctl flock-docker-entry flock-leader flock-sim flock-swarm flock-view; do
    echo "$out" | sed -n 2p | grep -qw -- "$b" || fail "$b missing from /opt/flock/bin"
  done
  for b in flock-experiment flock-mocap-bridge flock-tello-bridge; do
    echo "$out" | sed -n 2p | grep -qw -- "$b" && fail "$b is in the image; the swarm does not run it"
  done
  echo "$out" | grep -q help-ok || fail "flock-swarm --help does not run in the image"
  ok "the five processes, flock-view and the entry script, their data ($(echo "$out" | sed -n 3p)), no bridges"
  docker run --rm "$IMAGE" python3 -c 'import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot' \
    || fail "matplotlib (the monitor's plots) does not import"
  ok "matplotlib imports (Agg)"
  echo "image $IMAGE: $(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1/1e6}') ($(elapsed))"
  exit 0
}

TAG="flocktest$$$(date +%s | tail -c 5)"
PROJECTS=()
declare -A FILES
NETWORKS=()
# dc PROJECT ARGS...: compose on the project's file (paths relative to docker/).
dc() { local p=$1; shift; "${COMPOSE[@]}" -p "$p" -f "${FILES[$p]:-$SRC/docker/compose.yaml}" --project-directory "$SRC/docker" "$@"; }
cleanup() {
  for p in "${PROJECTS[@]:-}"; do
    [ -n "$p" ] || continue
    dc "$p" logs --no-color > "$WORK/$p.log" 2>&1 || true
    dc "$p" down -t 5 --remove-orphans > /dev/null 2>&1 || true
    # containers of a second compose file (split) that the first one does not name
    docker ps -aq --filter "label=com.docker.compose.project=$p" | xargs -r docker rm -f > /dev/null 2>&1 || true
  done
  for n in "${NETWORKS[@]:-}"; do [ -n "$n" ] && docker network rm "$n" > /dev/null 2>&1 || true; done
  [ -z "${EVENTS_PID:-}" ] || kill "$EVENTS_PID" 2> /dev/null || true
}
trap cleanup EXIT

# cid PROJECT SERVICE: the container's id (Compose v1 and v2 name containers differently).
cid() { docker ps -aq --filter "label=com.docker.compose.project=$1" --filter "label=com.docker.compose.service=$2" | head -1; }
now_iso() { date -u +%Y-%m-%dT%H:%M:%S.%NZ; }
# monitor_t PROJECT: the monitor's latest progress time (s after START), or -1.
monitor_t() {
  docker logs "$(cid "$1" monitor)" 2>&1 | awk '/^t= *[0-9.]+ s \|/ { sub(/^t= */, ""); t = $1 } END { print (t == "" ? -1 : t) }'
}
last_progress() { docker logs "$(cid "$1" monitor)" 2>&1 | grep '^t=' | tail -1; }
# wait_start PROJECT N: until the monitor has seen N vehicles and sent START (bounded).
wait_start() {
  local end=$((SECONDS + 150))
  until docker logs "$(cid "$1" monitor)" 2>&1 | grep "mission START to all" > /dev/null; do
    [ $SECONDS -lt $end ] || fail "no START within 150 s: $(docker logs "$(cid "$1" monitor)" 2>&1 | tail -5)"
    [ "$(docker inspect -f '{{.State.Running}}' "$(cid "$1" monitor)")" = true ] \
      || fail "the monitor exited before START: $(docker logs "$(cid "$1" monitor)" 2>&1 | tail -5)"
    sleep 1
  done
  docker logs "$(cid "$1" monitor)" 2>&1 | grep "$2 vehicles up" > /dev/null \
    || fail "the monitor started without all $2 vehicles: $(docker logs "$(cid "$1" monitor)" 2>&1 | grep 'vehicles up')"
}
# wait_t PROJECT T: until the monitor's clock passes T s (bounded: T + 90 s of wall time).
wait_t() {
  local end=$((SECONDS + ${2%.*} + 90))
  while python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$(monitor_t "$1")" "$2"; do
    [ $SECONDS -lt $end ] || fail "the monitor's clock did not reach $2 s"
    sleep 0.5
  done
}
# logs_since PROJECT SERVICE ISO: the service's log lines after ISO.
logs_since() { docker logs --since "$3" "$(cid "$1" "$2")" 2>&1; }
ctl() {  # ctl PROJECT ARGS...: flock-ctl inside the sim's container (on the swarm's network)
  local p=$1; shift
  docker exec "$(cid "$p" sim)" flock-docker-entry flock-ctl "$@" --domain "$FLOCK_DOMAIN" --swarm "$FLOCK_SWARM"
}

export FLOCK_RUNS="$WORK/runs" FLOCK_DOMAIN=7 FLOCK_SWARM=compose FLOCK_IMAGE="$IMAGE"
mkdir -p "$FLOCK_RUNS"

case "$CASE" in
swarm)
  P="${TAG}s"
  PROJECTS+=("$P")
  NET="${P}_swarm"
  # With the Discovery Server: with multicast discovery, a container whose network came back was
  # not rediscovered (docs/docker.md, "Faults").
  export FLOCK_RUN=compose FLOCK_DURATION=900 COMPOSE_PROFILES=discovery  # ended by `compose down` mid-run
  dc "$P" up -d > "$WORK/up.log" 2>&1 || fail "compose up: $(cat "$WORK/up.log")"
  wait_start "$P" 7
  START_ISO=$(docker logs --timestamps "$(cid "$P" monitor)" 2>&1 | grep "mission START to all" | awk '{print $1}')
  ok "7 vehicles in 10 containers (with the Discovery Server), START ($(elapsed))"
  wait_t "$P" 35
  echo "  formed: $(last_progress "$P")"

  # 1. The network of agent 4's container goes away.
  A4=$(cid "$P" agent-4)
  IP4=$(docker inspect -f "{{(index .NetworkSettings.Networks \"$NET\").IPAddress}}" "$A4")
  CUT_ISO=$(now_iso)
  docker network disconnect "$NET" "$A4"
  wait_t "$P" 47
  echo "  cut:    $(last_progress "$P")"
  log4=$(logs_since "$P" agent-4 "$CUT_ISO")
  echo "$log4" | grep "FLOCKING -> HOLD (pose-lost)" > /dev/null || fail "agent 4 did not hold after the cut: $(echo "$log4" | grep mode)"
  echo "$log4" | grep "HOLD -> LANDING (pose-lost)" > /dev/null || fail "agent 4 did not land after the cut: $(echo "$log4" | grep mode)"
  ok "agent 4, cut off: HOLD (pose-lost), then LANDING"
  RECONNECT_ISO=$(now_iso)
  docker network connect "$NET" "$A4"
  IP4B=$(docker inspect -f "{{(index .NetworkSettings.Networks \"$NET\").IPAddress}}" "$A4")
  echo "  agent 4 reconnected ($IP4 -> $IP4B)"
  # 2. It rejoins: the operator takes it off and starts it again (it stays down until TAKEOFF).
  sleep 3
  ctl "$P" takeoff --id 4 > "$WORK/takeoff.out" 2>&1 || fail "takeoff --id 4: $(cat "$WORK/takeoff.out")"
  sleep 1
  ctl "$P" start --id 4 > "$WORK/start4.out" 2>&1 || fail "start --id 4: $(cat "$WORK/start4.out")"
  START4_ISO=$(now_iso)
  ok "agent 4 takes off and flocks again: $(tail -1 "$WORK/start4.out")"
  T_START4=$(monitor_t "$P")
  # It landed where it was cut off and the flock flew on: catching up at v_max takes up to ~40 s.
  wait_t "$P" "$(python3 -c "print(float('$T_START4') + 50)")"
  echo "  rejoin: $(last_progress "$P")"

  # 3. The leader's container is killed, then started again.
  KILL_ISO=$(now_iso)
  docker kill "$(cid "$P" leader)" > /dev/null
  T_KILL=$(monitor_t "$P")
  wait_t "$P" "$(python3 -c "print(float('$T_KILL') + 6)")"
  echo "  no leader: $(last_progress "$P")"
  for i in 2 3 4 5 6 7; do
    logs_since "$P" "agent-$i" "$KILL_ISO" | grep "FLOCKING -> HOLD (leader-lost)" > /dev/null \
      || fail "agent $i did not hold when the leader died: $(logs_since "$P" "agent-$i" "$KILL_ISO" | grep mode)"
  done
  ok "every follower held (leader-lost) when the leader's container was killed"
  RESTART_ISO=$(now_iso)
  docker start "$(cid "$P" leader)" > /dev/null
  T_RESTART=$(monitor_t "$P")
  wait_t "$P" "$(python3 -c "print(float('$T_RESTART') + 15)")"
  echo "  leader back: $(last_progress "$P")"
  for i in 2 3 4 5 6 7; do
    logs_since "$P" "agent-$i" "$RESTART_ISO" | grep "HOLD -> FLOCKING" > /dev/null \
      || fail "agent $i did not resume after the leader's restart: $(logs_since "$P" "agent-$i" "$RESTART_ISO" | grep mode)"
  done
  ok "every follower resumed flocking after the leader's container started again"

  # 4. compose down mid-run: each container's exit code from the engine's events.
  docker events --filter "label=com.docker.compose.project=$P" --filter event=die \
    --format '{{index .Actor.Attributes "com.docker.compose.service"}} {{.Actor.Attributes.exitCode}}' > "$WORK/die.txt" &
  EVENTS_PID=$!
  sleep 1
  T_DOWN=$SECONDS
  dc "$P" logs --no-color > "$WORK/$P.log" 2>&1 || true
  dc "$P" down > "$WORK/down.log" 2>&1 || fail "compose down: $(cat "$WORK/down.log")"
  DOWN_S=$((SECONDS - T_DOWN))
  sleep 1
  kill "$EVENTS_PID" 2> /dev/null || true
  EVENTS_PID=""
  sort "$WORK/die.txt" | sed 's/^/  exit: /'
  [ "$(wc -l < "$WORK/die.txt")" -eq 10 ] || fail "expected 10 containers to stop, saw $(wc -l < "$WORK/die.txt")"
  awk '$2 != 0 { bad = 1 } END { exit bad }' "$WORK/die.txt" || fail "a container did not exit 0 on compose down"
  [ "$DOWN_S" -lt 60 ] || fail "compose down took $DOWN_S s (the monitor's grace period is 60 s, the others' 10 s)"
  ok "compose down: every container exited 0, in $DOWN_S s"

  python3 - "$FLOCK_RUNS/compose" "$START_ISO" "$CUT_ISO" "$RECONNECT_ISO" "$START4_ISO" "$KILL_ISO" "$RESTART_ISO" <<'PY'
import csv, datetime, json, math, os, sys
run = sys.argv[1]
def wall(iso):  # RFC 3339 with nanoseconds -> seconds
    d, frac = iso.rstrip("Z").split(".")
    return datetime.datetime.strptime(d, "%Y-%m-%dT%H:%M:%S").replace(tzinfo=datetime.timezone.utc).timestamp() + float("0." + frac)
t0 = wall(sys.argv[2])
cut, reconnect, start4, kill, restart = (wall(a) - t0 for a in sys.argv[3:8])
ok = True
def check(c, msg):
    global ok
    print(("ok:   " if c else "FAIL: ") + msg)
    ok = ok and c
files = ["timeseries.csv", "summary.json", "supervisor.json", "trajectories.png", "order.png", "distances.png"]
missing = [f for f in files if not os.path.exists(os.path.join(run, f))]
check(not missing, "run folder complete after compose down (%s)%s" % (", ".join(files), " missing " + str(missing) if missing else ""))
s = json.load(open(os.path.join(run, "summary.json")))
check(s["interrupted"] is True, "summary.json records the interruption")
frames = {}
for r in csv.DictReader(open(os.path.join(run, "timeseries.csv"))):
    frames.setdefault(float(r["t_s"]), {})[int(r["id"])] = r
ts = sorted(frames)
def window(a, b): return [frames[t] for t in ts if a <= t < b]
formed = window(cut - 10, cut)
order = [float(next(iter(f.values()))["order"]) for f in formed]
# Formed: a high mean, and no second of it below 0.85 (one 50 ms frame of a turn may dip lower: a
# fresh-clone run had a single frame at 0.849 in a 0.954-mean window; an unformed flock stays far
# below for seconds).
per_s = max(1, len(order) // 10)
second_means = [sum(order[i:i + per_s]) / len(order[i:i + per_s]) for i in range(0, len(order), per_s)]
check(len(formed) > 100 and min(second_means) >= 0.85 and sum(order) / len(order) >= 0.93,
      "formed before the cut: order mean %.3f, lowest 1-s mean %.3f (lowest frame %.3f) over the 10 s before it"
      % (sum(order) / len(order), min(second_means), min(order)))
check(all(len(f) == 7 and all(r["mode"] == "FLOCKING" for r in f.values()) for f in formed[-20:]),
      "all 7 vehicles FLOCKING in the last second before the cut")
check(s["unsafe_steps"] == 0 and s["d_min_m"] >= 0.24,
      "safe throughout, the cut-off vehicle included: d_min %.3f m, 0 unsafe steps (%d)" % (s["d_min_m"], s["unsafe_steps"]))
cutw = window(cut + 1, reconnect)
others = [2, 3, 5, 6, 7]
fl = [sum(f.get(i, {}).get("mode") == "FLOCKING" for i in others) / len(others) for f in cutw]
check(cutw and sum(fl) / len(fl) >= 0.9, "while agent 4 was cut off the others flew on: FLOCKING %.0f %% of the time" % (100 * sum(fl) / max(1, len(fl))))
def dist(a, b): return math.dist([float(a["px_m"]), float(a["py_m"]), float(a["pz_m"])], [float(b["px_m"]), float(b["py_m"]), float(b["pz_m"])])
d4 = [min(dist(f[4], f[i]) for i in f if i != 4) for f in cutw if 4 in f]
check(d4 and min(d4) >= 0.24, "they kept their distance from it: %.3f m at least (%d frames with it airborne)" % (min(d4) if d4 else float("nan"), len(d4)))
rej = window(start4 + 15, kill)
near = [min(dist(f[4], f[i]) for i in f if i != 4) for f in rej if 4 in f]
# Agent 4 flocks in the last second before the leader's kill, except in frames where every
# follower held at once: a loaded host now and then stalls every pose past pose_timeout_s (one
# fresh-clone run: all vehicles, the leader too, in HOLD for one 50 ms frame), which is not agent
# 4's doing.
last = rej[-20:]
def others_flock(f): return any(f.get(i, {}).get("mode") == "FLOCKING" for i in others)
check(last and all(f.get(4, {}).get("mode") == "FLOCKING" or not others_flock(f) for f in last)
      and sum(f.get(4, {}).get("mode") == "FLOCKING" for f in last) >= 0.8 * len(last),
      "agent 4 FLOCKING again after takeoff + start (%d of the last %d frames; the others held in the rest)"
      % (sum(f.get(4, {}).get("mode") == "FLOCKING" for f in last), len(last)))
check(near and max(near[-20:]) <= 2.0 * s["desired_distance_m"],
      "agent 4 rejoined: nearest neighbour %.2f m (<= 2 d_des = %.2f m) before the leader's kill" % (max(near[-20:]) if near else float("nan"), 2 * s["desired_distance_m"]))
held = window(kill + 1.5, restart)
h = [sum(f.get(i, {}).get("mode") == "HOLD" for i in range(2, 8)) / 6 for f in held]
check(held and sum(h) / len(h) >= 0.9, "without the leader the followers held: HOLD %.0f %% of the time" % (100 * sum(h) / max(1, len(h))))
back = window(restart + 10, ts[-1] + 1)
b = [sum(f.get(i, {}).get("mode") == "FLOCKING" for i in range(1, 8)) / 7 for f in back]
check(back and sum(b) / len(b) >= 0.9, "the restarted leader and the followers flocked again: FLOCKING %.0f %%" % (100 * sum(b) / max(1, len(b))))
print("summary: order mean %.3f, d_min %.3f m, unsafe %d, formation %.1f s, latency p50/p99 %.1f/%.1f ms, deadline misses %d, run %.0f s"
      % (s["order_mean"], s["d_min_m"], s["unsafe_steps"], s["formation_time_s"] or float("nan"),
         s["latency_us_p50"] / 1e3, s["latency_us_p99"] / 1e3, s["deadline_misses"], s["duration_s"]))
sys.exit(0 if ok else 1)
PY
  echo "swarm case: $(elapsed)"
  ;;
multicast)
  # The README's quick start as written (docker/compose.yaml, multicast discovery), 30 s of flight.
  P="${TAG}m"
  PROJECTS+=("$P")
  unset COMPOSE_PROFILES
  export FLOCK_RUN=compose FLOCK_DURATION=30
  timeout 300 "${COMPOSE[@]}" -p "$P" -f "$SRC/docker/compose.yaml" --project-directory "$SRC/docker" up --no-color --exit-code-from monitor \
    > "$WORK/up.log" 2>&1 || fail "compose up (at most 300 s): exit $?: $(tail -20 "$WORK/up.log")"
  grep "mission START to all" "$WORK/up.log" > /dev/null || fail "no START: $(tail -20 "$WORK/up.log")"
  grep -E "monitor.*t= +[0-9.]+ s \|" "$WORK/up.log" | tail -2 | sed 's/^/  /'
  python3 - "$FLOCK_RUNS/compose" <<'PY'
import json, os, sys
run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
files = ["timeseries.csv", "summary.json", "supervisor.json", "trajectories.png", "order.png", "distances.png"]
missing = [f for f in files if not os.path.exists(os.path.join(run, f))]
ok = not missing and s["vehicles"] == 7 and s["unsafe_steps"] == 0 and s["d_min_m"] >= 0.24 and s["order_mean"] >= 0.8
print(("ok:   " if ok else "FAIL: ") + "7 vehicles flock over multicast discovery: order mean %.3f, d_min %.3f m, %d unsafe steps, formation %s s%s"
      % (s["order_mean"], s["d_min_m"], s["unsafe_steps"], s["formation_time_s"], ", missing " + str(missing) if missing else ""))
sys.exit(0 if ok else 1)
PY
  echo "multicast case: $(elapsed)"
  ;;
split)
  # Two "hosts": project A flies the sim, the leader, agents 2-4, the monitor and the Discovery
  # Server; project B agents 5-7. Both join one Docker network made here (the LAN); every process
  # is a client of the server (no multicast discovery). The template of a LAN run (docs/docker.md).
  LAN="${TAG}_lan"
  docker network create "$LAN" > /dev/null
  NETWORKS+=("$LAN")
  PA="${TAG}a" PB="${TAG}b"
  FILES[$PA]="$WORK/host-a.yaml" FILES[$PB]="$WORK/host-b.yaml"
  bash "$SRC/docker/compose.sh" 7 "${FILES[$PA]}" --agents 2-4 --network "$LAN" 2> /dev/null
  bash "$SRC/docker/compose.sh" 7 "${FILES[$PB]}" --agents 5-7 --agents-only --network "$LAN" 2> /dev/null
  export FLOCK_RUN=split FLOCK_DURATION=30 COMPOSE_PROFILES=discovery
  PROJECTS+=("$PA" "$PB")
  dc "$PA" up -d > "$WORK/up-a.log" 2>&1 || fail "compose up (host A): $(cat "$WORK/up-a.log")"
  dc "$PB" up -d > "$WORK/up-b.log" 2>&1 || fail "compose up (host B): $(cat "$WORK/up-b.log")"
  wait_start "$PA" 7
  ok "7 vehicles over two compose projects, START ($(elapsed))"
  for s in sim leader agent-2 monitor; do
    docker logs "$(cid "$PA" "$s")" 2>&1 | grep "flock-docker-entry: Discovery Server discovery" > /dev/null || fail "host A's $s is no client of the server"
  done
  for i in 5 6 7; do
    docker logs "$(cid "$PB" "agent-$i")" 2>&1 | grep "flock-docker-entry: Discovery Server discovery" > /dev/null || fail "host B's agent $i is no client of the server"
  done
  ok "every process found the others through the Discovery Server container"
  rc=$(timeout 150 docker wait "$(cid "$PA" monitor)") || fail "the monitor did not finish within 150 s"
  [ "$rc" = 0 ] || fail "the monitor exited $rc: $(docker logs "$(cid "$PA" monitor)" 2>&1 | tail -5)"
  echo "  $(docker logs "$(cid "$PA" monitor)" 2>&1 | grep 'run folder')"
  python3 - "$FLOCK_RUNS/split/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ok = s["vehicles"] == 7 and s["unsafe_steps"] == 0 and s["d_min_m"] >= 0.24 and s["order_mean"] >= 0.8
print(("ok:   " if ok else "FAIL: ") + "one flock over both hosts: %d vehicles, order mean %.3f, d_min %.3f m, %d unsafe steps"
      % (s["vehicles"], s["order_mean"], s["d_min_m"], s["unsafe_steps"]))
sys.exit(0 if ok else 1)
PY
  echo "split case: $(elapsed)"
  ;;
*) fail "CASE is image, multicast, swarm or split" ;;
esac
