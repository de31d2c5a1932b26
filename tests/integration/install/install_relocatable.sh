#!/usr/bin/env bash
# Installable and relocatable (issue 10, item 5): `cmake --install BUILD --prefix P` lays out
# P/bin and P/share/flock/{presets,scenarios,dds,scripts}; then, with the source tree and the build
# tree hidden (a private mount namespace with an empty tmpfs over each) and no FLOCK_* variable
# set, P/bin/flock-swarm flies a 7-vehicle swarm from another directory.
# Usage: install_relocatable.sh BUILD_DIR WORK_DIR DOMAIN
set -euo pipefail
BUILD="$(cd "${1:?usage: $0 BUILD_DIR WORK_DIR DOMAIN}" && pwd)"
WORK="${2:?}"
DOMAIN=$((${3:?} + ${FLOCK_TEST_DOMAIN_SHIFT:-0}))
SRC="$(cd "$(dirname "$0")/../../.." && pwd)"
DURATION_S="${DURATION_S:-12}"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"
mkdir -p "$WORK"
# The prefix and the run folder live outside the build tree, which gets hidden below.
TMP="$(mktemp -d /tmp/flock-install.XXXXXX)"
trap 'cp -r "$TMP/elsewhere" "$WORK/" 2>/dev/null || true; rm -rf "$TMP"' EXIT
P="$TMP/prefix"
mkdir -p "$TMP/elsewhere"
cmake --install "$BUILD" --prefix "$P" > "$WORK/install.log" || fail "cmake --install failed (see $WORK/install.log)"
for f in bin/flock-swarm bin/flock-agent bin/flock-leader bin/flock-sim bin/flock-ctl bin/flock-mocap-bridge \
         bin/flock-tello-bridge bin/flock-experiment share/flock/presets/paper-tuned.conf \
         share/flock/scenarios/paper-sim.conf share/flock/dds/flock_profiles.xml share/flock/scripts/plot_run.py share/flock/scripts/keystore.sh share/flock/dds/security/governance.xml; do
  [ -e "$P/$f" ] || fail "the install has no $f"
done
echo "ok:   the install lays out bin/ and share/flock/{presets,scenarios,dds,scripts}"
# Nothing the binaries need may still point into the source or build tree.
if find "$P" -type l | grep -q .; then fail "the install contains symbolic links: $(find "$P" -type l | head -3)"; fi
env -u FLOCK_PRESET_DIR -u FLOCK_SCENARIO_DIR -u FLOCK_DDS_PROFILES -u FLOCK_SCRIPT_DIR -u FLOCK_DATA_DIR \
  unshare --mount --propagation private bash -c '
    set -euo pipefail
    case "$2/" in "$1"/*) ;; *) mount -t tmpfs none "$2" ;; esac  # a build tree outside the sources
    mount -t tmpfs none "$1"
    [ ! -e "$1/CMakeLists.txt" ] || { echo "FAIL: the source tree is still visible"; exit 1; }
    cd "$3"
    "$4/bin/flock-swarm" --vehicles 7 --duration "$5" --domain "$6" --swarm it-install --out run > swarm.out 2>&1
  ' _ "$SRC" "$BUILD" "$TMP/elsewhere" "$P" "$DURATION_S" "$DOMAIN" \
  || fail "the installed flock-swarm failed with the source tree hidden: $(tail -5 "$TMP/elsewhere/swarm.out")"
python3 - "$TMP/elsewhere/run/summary.json" "$DURATION_S" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
ok = s["vehicles"] == 7 and s["preset"] == "paper-tuned" and s["duration_s"] >= float(sys.argv[2]) - 2
print(("ok:   " if ok else "FAIL: ") + "the installed flock-swarm flew %d vehicles for %.1f s on preset %s from another directory, "
      "source tree hidden" % (s["vehicles"], s["duration_s"], s["preset"]))
sys.exit(0 if ok else 1)
PY
