#!/usr/bin/env bash
# Base images for the swarm's containers, with or without a container registry.
#   scripts/docker-base.sh build     the base of docker/Dockerfile (compiles inside Docker):
#                                    debian:bookworm if the engine has it or can pull it, else
#                                    flock-base:bookworm, made with debootstrap --variant=minbase
#   scripts/docker-base.sh runtime   the base of docker/Dockerfile.host (no registry, no network in
#                                    the build): debootstrap --variant=minbase plus the processes'
#                                    runtime packages, as flock-runtime-base:bookworm-KEY
# Prints the image name on stdout (progress on stderr). An image that exists is reused: KEY hashes
# the package list, the mirror and this script, so a second run costs one `docker image inspect`.
# debootstrap needs root (scripts/install-deps.sh installs it). FLOCK_DEBIAN_MIRROR picks the mirror
# (default: http://deb.debian.org/debian); FLOCK_DOCKER_WORK the scratch folder (default build/docker).
set -euo pipefail
cd "$(dirname "$0")/.."
KIND="${1:-runtime}"
MIRROR="${FLOCK_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
WORK="${FLOCK_DOCKER_WORK:-$PWD/build/docker}"
# What the installed processes load (ldd on build/bin/flock-*: Fast DDS, Fast CDR, spdlog, fmt and
# their dependencies), fast-discovery-server for the Discovery Server container, and matplotlib for
# the monitor's PNG plots (scripts/plot_run.py, Agg backend). python3-munkres, libblas3 and
# liblapack3 pick the small alternatives of python3-fonttools' and numpy's dependencies (otherwise
# apt takes scipy, which pulls pythran, gcc and the boost headers, and OpenBLAS).
RUNTIME_PACKAGES=(libfastrtps2.9 libfastcdr1 libspdlog1.10 libfmt9 fastdds-tools python3-matplotlib
                  python3-munkres libblas3 liblapack3)
# Dependencies that no process loads (matplotlib's Agg backend imports neither sympy, Tk nor lxml;
# fontTools reads neither unicode-data nor ICU for it). They are purged after the install, dependencies ignored: the
# runtime base never runs apt again.
UNUSED_PACKAGES=(python3-sympy python3-mpmath unicode-data python3-pil.imagetk python3-tk tk8.6-blt2.5 blt
                 libtk8.6 libtcl8.6 python3-lxml libxslt1.1 libxml2 libicu72)
# The image's user: every process runs as flock (uid/gid 990), never as root.
FLOCK_UID=990
log() { echo "docker-base: $*" >&2; }
have_image() { docker image inspect "$1" > /dev/null 2>&1; }

command -v docker > /dev/null || { log "no docker client"; exit 1; }
docker info > /dev/null 2>&1 || { log "no Docker engine reachable"; exit 1; }

case "$KIND" in
  build)
    if have_image debian:bookworm; then echo debian:bookworm; exit 0; fi
    if timeout 120 docker pull -q debian:bookworm > /dev/null 2>&1; then echo debian:bookworm; exit 0; fi
    log "debian:bookworm is not available and cannot be pulled: making flock-base:bookworm"
    IMAGE=flock-base:bookworm
    INCLUDE=()
    ;;
  runtime)
    INCLUDE=("${RUNTIME_PACKAGES[@]}")
    KEY=$( (printf '%s\n' "${INCLUDE[@]}" "$MIRROR"; cat "$0") | sha256sum | cut -c1-12)
    IMAGE="flock-runtime-base:bookworm-$KEY"
    ;;
  *) log "usage: $0 build|runtime"; exit 2 ;;
esac
if have_image "$IMAGE"; then
  log "$IMAGE exists (cached)"
  echo "$IMAGE"
  exit 0
fi

[ "$(id -u)" -eq 0 ] || { log "debootstrap needs root (run as root, or build $IMAGE elsewhere)"; exit 1; }
command -v debootstrap > /dev/null || { log "no debootstrap: run scripts/install-deps.sh"; exit 1; }
mkdir -p "$WORK"
# One debootstrap at a time per image (parallel test runs share the result).
exec 9> "$WORK/${IMAGE//[:\/]/_}.lock"
flock 9
if have_image "$IMAGE"; then echo "$IMAGE"; exit 0; fi
ROOT="$WORK/rootfs-${IMAGE//[:\/]/_}"
# debootstrap mounts /proc and /sys inside the tree while it runs: never delete through a mount
# an interrupted run left behind.
unmount_tree() {
  awk -v r="$ROOT/" 'index($2 "/", r) == 1 { print $2 }' /proc/mounts | sort -r | while read -r m; do umount -l "$m" || true; done
}
clean_tree() { unmount_tree; rm -rf --one-file-system "$ROOT"; }
clean_tree
trap clean_tree EXIT
trap "exit 1" INT TERM
t0=$(date +%s)
mkdir -p "$WORK/debs"  # downloaded .debs, kept for the next debootstrap
log "debootstrap --variant=minbase bookworm (a minute or two)"
if ! debootstrap --variant=minbase --cache-dir="$WORK/debs" bookworm "$ROOT" "$MIRROR" > "$WORK/debootstrap.log" 2>&1; then
  tail -20 "$WORK/debootstrap.log" >&2
  log "debootstrap failed (log: $WORK/debootstrap.log)"
  exit 1
fi
ta=$(date +%s)
if [ ${#INCLUDE[@]} -gt 0 ]; then
  # apt in the new tree, through the host's network (debootstrap's own --include pulled gcc, scipy
  # and the Python headers in for matplotlib).
  log "apt-get install --no-install-recommends ${INCLUDE[*]}"
  if ! chroot "$ROOT" sh -c "export DEBIAN_FRONTEND=noninteractive; apt-get update -q && apt-get install -y -q --no-install-recommends ${INCLUDE[*]}" \
      > "$WORK/apt.log" 2>&1; then
    tail -20 "$WORK/apt.log" >&2
    log "apt-get in the new tree failed (log: $WORK/apt.log)"
    exit 1
  fi
  chroot "$ROOT" dpkg --purge --force-depends "${UNUSED_PACKAGES[@]}" >> "$WORK/apt.log" 2>&1
  chroot "$ROOT" useradd --system --uid "$FLOCK_UID" --user-group --create-home --home-dir /home/flock flock
fi
t1=$(date +%s)
# As Debian's own images: no downloaded .debs, no apt lists. The runtime base never runs apt or
# reads a manual, so it also drops the docs, man pages and translations.
rm -rf "$ROOT"/var/cache/apt/archives/*.deb "$ROOT"/var/cache/apt/*.bin "$ROOT"/var/lib/apt/lists/* "$ROOT"/var/log/*.log "$ROOT"/tmp/*
if [ "$KIND" = runtime ]; then
  rm -rf "$ROOT"/usr/share/doc/* "$ROOT"/usr/share/man/* "$ROOT"/usr/share/info/* "$ROOT"/usr/share/locale/* \
         "$ROOT"/var/cache/debconf/*-old "$ROOT"/var/lib/dpkg/*-old
fi
unmount_tree
tar --numeric-owner --one-file-system -C "$ROOT" -c . \
  | docker import --change 'CMD ["/bin/bash"]' --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
      - "$IMAGE" > /dev/null
# Earlier bases of the same kind (another package list) are only untagged if an image still uses them.
docker images --format '{{.Repository}}:{{.Tag}}' "${IMAGE%%:*}" | grep -vx "$IMAGE" | xargs -r docker rmi > /dev/null 2>&1 || true
log "$IMAGE made: debootstrap $((ta - t0)) s, apt $((t1 - ta)) s, import $(($(date +%s) - t1)) s, $(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1/1e6}')"
echo "$IMAGE"
