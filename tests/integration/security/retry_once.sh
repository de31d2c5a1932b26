#!/usr/bin/env bash
# Runs a secure-swarm test, and once more if it fails. Fast DDS 2.9 can lose the last message of
# a DDS-Security handshake on a loaded host, and never retries it: that pair of processes then
# never sees each other (docs/security.md, "Limits"). The first attempt's output stays above the
# second's; a test that fails twice fails.
set -uo pipefail
test_script="$1"
work="$3"
bash "$test_script" "$2" "$work"
rc=$?
[ "$rc" -eq 0 ] && exit 0
echo "retry_once: attempt 1 of $(basename "$test_script") failed (exit $rc); a lost secure handshake is the known cause under load: attempt 2"
rm -rf "$work.attempt1"
mv "$work" "$work.attempt1" 2>/dev/null || true
bash "$test_script" "$2" "$work"
