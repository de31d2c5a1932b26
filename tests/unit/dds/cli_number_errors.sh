#!/usr/bin/env bash
# Bad numbers on the command line of the DDS processes must stop them before they start, with a
# message naming the value: trailing garbage, nan/inf, vehicle ids above 254 (DDS ids are
# 1..254) and out-of-range bridge timing. Each process gets 15 s; one that starts flying fails.
# Bad input exits 2 (common/exit_code.hpp), whether CLI11 or the process itself refuses it.
# usage: cli_number_errors.sh BIN_DIR
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
D=(--domain $((139 + ${FLOCK_TEST_DOMAIN_SHIFT:-0})) --swarm cli-errors-$$)
expect() {  # expect NAME PATTERN BINARY ARGS...
  local name=$1 pattern=$2 exe=$3
  shift 3
  timeout 15 "$bin/$exe" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -ne 2 ] || ! grep -qF -- "$pattern" "$tmp/err" "$tmp/out"; then
    echo "FAIL $name: exit $rc, output: $(head -c 300 "$tmp/err") $(head -c 300 "$tmp/out")"
    fails=$((fails + 1))
  else
    echo "ok   $name (exit $rc): $(grep -hF -- "$pattern" "$tmp/err" "$tmp/out" | head -n1)"
  fi
}
expect sim-drop-garbage "'1.5x' is not a finite number" flock-sim "${D[@]}" --drop-pose 2@1.5x
expect sim-drop-nan "'nan' is not a finite number" flock-sim "${D[@]}" --drop-pose 2@nan
expect sim-drop-id "'2x' is not an integer" flock-sim "${D[@]}" --drop-pose 2x@3
expect sim-drop-id-range "'300' must be in 1..254" flock-sim "${D[@]}" --drop-pose 300@3
expect swarm-fault-time "'5s' is not a finite number" flock-swarm "${D[@]}" --fault 5s:kill:2 --out "$tmp/run"
expect swarm-fault-id "'2junk' is not an integer" flock-swarm "${D[@]}" --fault 5:kill:2junk --out "$tmp/run"
expect swarm-duration-inf "'inf' is not a finite number" flock-swarm "${D[@]}" --duration inf --out "$tmp/run"
expect swarm-vehicle-arg-id "--vehicle-arg '9=--log-level=debug': no vehicle 9" flock-swarm "${D[@]}" \
  --vehicle-arg 9=--log-level=debug --out "$tmp/run"
expect swarm-vehicle-arg-form "--vehicle-arg 'junk': expected N=FLAG" flock-swarm "${D[@]}" --vehicle-arg junk --out "$tmp/run"
expect agent-handshake-stall "'0' must be in" flock-agent "${D[@]}" --id 2 --handshake-stall-s 0
expect agent-stall-once-alone "--dds-stall-handshake-once needs --dds-stall-handshake-with NAME" flock-agent "${D[@]}" \
  --id 2 --dds-stall-handshake-once
expect tello-drone-id "vehicle id '255' must be in 1..254" flock-tello-bridge "${D[@]}" --drone 255=127.0.0.1
expect tello-rc-resend "'-1' must be in" flock-tello-bridge "${D[@]}" --drone 2=127.0.0.1 --rc-resend-s -1
expect tello-rc-resend-nan "'nan' is not a finite number" flock-tello-bridge "${D[@]}" --drone 2=127.0.0.1 --rc-resend-s nan
expect tello-pose-timeout "'0' must be in" flock-tello-bridge "${D[@]}" --drone 2=127.0.0.1 --pose-timeout-s 0
expect tello-land-before-hover "--land-after-s 0.1 must be greater than --hover-after-s 0.5" flock-tello-bridge "${D[@]}" \
  --drone 2=127.0.0.1 --hover-after-s 0.5 --land-after-s 0.1
expect mocap-body-id "vehicle id '300' must be in 1..254" flock-mocap-bridge "${D[@]}" --body 1:300
expect mocap-rate-inf "'inf' is not a finite number" flock-mocap-bridge "${D[@]}" --body 1:2 --mocap-rate-hz inf
expect agent-ros2-swarm "--swarm 'it-swarm' is not a ROS 2 namespace name" flock-agent --domain $((139 + ${FLOCK_TEST_DOMAIN_SHIFT:-0})) \
  --swarm it-swarm --ros2-names --id 2
expect agent-id-check-nan "'nan' is not a finite number" flock-agent "${D[@]}" --id 2 --id-check-s nan
[ "$fails" -eq 0 ] || { echo "$fails case(s) failed"; exit 1; }
