#!/usr/bin/env bash
# Runs a secure-swarm test, and once more if it exits 77: it could not judge the swarm because
# Fast DDS 2.9 lost the last message of a DDS-Security handshake on a loaded host and never
# retried it, so a pair of processes never saw each other (docs/security.md, "Limits"). Any other
# failure is final. The first attempt's folder is kept as WORK.attempt1.
# Usage: retry_once.sh TEST_SCRIPT ARGS... (passed on to the test; its WORK_DIR is ARGS' 2nd, or
# $RETRY_WORK_DIR).
set -uo pipefail
test_script="$1"
work="${RETRY_WORK_DIR:-$3}"  # the test's WORK_DIR (RETRY_WORK_DIR where it is not the 2nd argument)
bash "$test_script" "${@:2}"
rc=$?
[ "$rc" -eq 77 ] || exit "$rc"
echo "retry_once: attempt 1 of $(basename "$test_script") could not judge the swarm (a lost handshake): attempt 2"
rm -rf "$work.attempt1"
mv "$work" "$work.attempt1" 2>/dev/null || true
bash "$test_script" "${@:2}"
