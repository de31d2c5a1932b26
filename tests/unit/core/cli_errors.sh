#!/usr/bin/env bash
# Bad input to flock-experiment must exit 2 with a message naming the problem.
# usage: cli_errors.sh PATH/TO/flock-experiment
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
expect() {  # expect NAME PATTERN ARGS...
  local name=$1 pattern=$2
  shift 2
  "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -ne 2 ] || ! grep -q -- "$pattern" "$tmp/err"; then
    echo "FAIL $name: exit $rc, stderr: $(head -c 300 "$tmp/err")"
    fails=$((fails + 1))
  else
    echo "ok   $name: $(head -n1 "$tmp/err")"
  fi
}
expect unknown-preset "unknown preset 'nope'" run --preset nope --out "$tmp/r"
expect unknown-scenario "unknown scenario 'nowhere'" run --scenario nowhere --out "$tmp/r"
printf '[mrf]\nhorizon_s = 0.5\nhorizon_seconds = 1\n' >"$tmp/badkey.conf"
expect bad-config-key "badkey.conf:3: unknown key 'mrf.horizon_seconds'" run --preset "$tmp/badkey.conf" --out "$tmp/r"
printf '[mrf]\nsmoothing = lots\n' >"$tmp/badvalue.conf"
expect bad-config-value "bad value for 'mrf.smoothing': 'lots'" run --preset "$tmp/badvalue.conf" --out "$tmp/r"
printf '[mrf]\nmax_speed_mps = -1\n' >"$tmp/range.conf"
expect out-of-range "mrf.max_speed_mps = -1" run --preset "$tmp/range.conf" --out "$tmp/r"
printf '[path]\nkind = waypoints\nwaypoints_file = %s/missing.txt\n' "$tmp" >"$tmp/wp.conf"
expect unreadable-waypoints "cannot read '$tmp/missing.txt'" run --preset "$tmp/wp.conf" --out "$tmp/r"
printf '0 0\n1 x\n' >"$tmp/badwp.txt"
printf '[path]\nkind = waypoints\nwaypoints_file = %s/badwp.txt\n' "$tmp" >"$tmp/wp2.conf"
expect malformed-waypoints "line 2" run --preset "$tmp/wp2.conf" --out "$tmp/r"
expect bad-controller "controller" run --controller boids --out "$tmp/r"
expect bad-set "expected section.key=value" run --set horizon --out "$tmp/r"
expect bad-flag "vehicles" run --vehicles 0 --out "$tmp/r"
expect too-many-vehicles "10001 not in range" run --vehicles 10001 --out "$tmp/r"
expect too-many-vehicles-set "scenario.vehicles = 20000 must be in 1..10000" run --set scenario.vehicles=20000 --out "$tmp/r"
expect bad-threads "threads" run --threads 0 --out "$tmp/r"
expect unreadable-preset "cannot read '$tmp/none.conf'" run --preset "$tmp/none.conf" --out "$tmp/r"
echo "$(( 14 - fails )) passed, $fails failed"
[ "$fails" -eq 0 ]
