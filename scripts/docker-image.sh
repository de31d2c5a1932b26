#!/usr/bin/env bash
# Builds the swarm's image flock:latest (docs/docker.md). Two paths:
#   scripts/docker-image.sh            registry-free (the default): the runtime base from
#                                      scripts/docker-base.sh runtime (debootstrap, cached) plus what
#                                      `cmake --install build --strip` produced from this checkout's
#                                      release build (packages installed and built first if needed);
#                                      no network in the docker build
#   scripts/docker-image.sh --compile  docker/Dockerfile: compiles inside Docker FROM debian:bookworm,
#                                      or FROM flock-base:bookworm (debootstrap) when no registry
#                                      serves it; its containers need the package archive
# FLOCK_IMAGE names the image (default flock:latest). Prints the time of each step.
set -euo pipefail
cd "$(dirname "$0")/.."
IMAGE="${FLOCK_IMAGE:-flock:latest}"
WORK="${FLOCK_DOCKER_WORK:-$PWD/build/docker}"
log() { echo "docker-image: $*" >&2; }
t0=$(date +%s)
previous=$(docker image inspect -f '{{.Id}}' "$IMAGE" 2> /dev/null || true)

if [ "${1:-}" = "--compile" ]; then
  base=$(./scripts/docker-base.sh build)
  t1=$(date +%s)
  docker build -q -f docker/Dockerfile --build-arg "BASE=$base" -t "$IMAGE" . > /dev/null
  log "$IMAGE from docker/Dockerfile FROM $base: base $((t1 - t0)) s, build $(($(date +%s) - t1)) s"
else
  [ -z "${1:-}" ] || { log "usage: $0 [--compile]"; exit 2; }
  ./scripts/install-deps.sh > /dev/null  # debootstrap and the build's packages (a no-op when present)
  base=$(./scripts/docker-base.sh runtime)
  t1=$(date +%s)
  # This checkout's processes, as the release preset builds them (a no-op when up to date).
  if [ -f build/CMakeCache.txt ]; then
    cmake --build build --target flock-sim flock-agent flock-leader flock-swarm flock-ctl flock-view > /dev/null
  else
    ./scripts/build.sh > /dev/null
  fi
  ctx="$WORK/context"
  rm -rf "$ctx"
  cmake --install build --prefix "$ctx/opt/flock" --strip > /dev/null
  # Only what the swarm's containers run (no bridges, no in-process runner).
  find "$ctx/opt/flock/bin" -mindepth 1 -maxdepth 1 \
    ! -name flock-sim ! -name flock-agent ! -name flock-leader ! -name flock-swarm ! -name flock-ctl ! -name flock-view \
    -exec rm -rf {} +
  install -m 755 docker/entry.sh "$ctx/opt/flock/bin/flock-docker-entry"
  t2=$(date +%s)
  docker build -q -f docker/Dockerfile.host --build-arg "BASE=$base" -t "$IMAGE" "$ctx" > /dev/null
  log "$IMAGE from docker/Dockerfile.host FROM $base: base $((t1 - t0)) s, install $((t2 - t1)) s, build $(($(date +%s) - t2)) s"
fi
# The image it replaces, unless a container still uses it (no dangling images pile up).
current=$(docker image inspect -f '{{.Id}}' "$IMAGE")
[ -z "$previous" ] || [ "$previous" = "$current" ] || docker rmi "$previous" > /dev/null 2>&1 || true
log "$IMAGE: $(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1/1e6}')"
