#!/bin/sh
# flock-docker-entry PROGRAM ARGS...: runs one of the swarm's processes in a container
# (installed as /opt/flock/bin/flock-docker-entry; compose calls every process through it).
#  - DDS over UDP only (containers share no /dev/shm). It appends the profile flags:
#    multicast discovery (profile udp_only) by default; with a Discovery Server, i.e. when
#    FLOCK_DISCOVERY_SERVER=HOST[:PORT] is set, or COMPOSE_PROFILES names "discovery" (then the
#    server is the compose service "discovery", port 11811), it waits until HOST resolves, writes a
#    copy of the profiles file with HOST's address in udp_only_discovery_client and uses that.
#  - The monitor's run folder is a bind mount owned by whoever made it on the host. Started as root
#    (compose's monitor service), it creates the --out folder, gives it to the owner of its parent
#    (to the image's user flock if that owner is root), and runs PROGRAM as that user, never as root.
set -eu
[ $# -ge 1 ] || { echo "usage: flock-docker-entry PROGRAM ARGS..." >&2; exit 2; }
DATA=/opt/flock/share/flock
server="${FLOCK_DISCOVERY_SERVER:-}"
case ",${COMPOSE_PROFILES:-}," in *,discovery,*) [ -n "$server" ] || server=discovery:11811 ;; esac

dds_args="--dds-profile udp_only"
if [ -n "$server" ]; then
  host="${server%:*}"
  port=11811
  [ "$host" = "$server" ] || port="${server##*:}"
  addr=""
  i=0
  while [ $i -lt 60 ]; do  # up to 30 s: the server's container may start after this one
    addr=$(getent ahostsv4 "$host" | awk 'NR == 1 { print $1 }') || true
    [ -n "$addr" ] && break
    i=$((i + 1))
    sleep 0.5
  done
  [ -n "$addr" ] || { echo "flock-docker-entry: Discovery Server '$host' does not resolve" >&2; exit 1; }
  profiles=$(mktemp /tmp/flock_profiles.XXXXXX.xml)
  sed "s#<address>127.0.0.1</address><port>11811</port>#<address>$addr</address><port>$port</port>#" \
    "$DATA/dds/flock_profiles.xml" > "$profiles"
  chmod 644 "$profiles"  # the monitor writes it as root and reads it as its run folder's owner
  dds_args="--dds-profile udp_only_discovery_client --dds-profiles-file $profiles"
  echo "flock-docker-entry: Discovery Server $host ($addr:$port)" >&2
fi

if [ "$(id -u)" -eq 0 ]; then
  out=""
  prev=""
  for a in "$@"; do
    [ "$prev" = "--out" ] && out="$a"
    case "$a" in --out=*) out="${a#--out=}" ;; esac
    prev="$a"
  done
  if [ -n "$out" ]; then
    parent=$(dirname "$out")
    mkdir -p "$parent"
    owner=$(stat -c %u:%g "$parent")
    case "$owner" in 0:*) owner="$(id -u flock):$(id -g flock)" ;; esac
    mkdir -p "$out"
    chown "$owner" "$out"
  else
    owner="$(id -u flock):$(id -g flock)"
  fi
  export HOME=/tmp
  # shellcheck disable=SC2086
  exec setpriv --reuid="${owner%:*}" --regid="${owner#*:}" --clear-groups -- "$@" $dds_args
fi
# shellcheck disable=SC2086
exec "$@" $dds_args
