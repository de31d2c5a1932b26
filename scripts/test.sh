#!/usr/bin/env bash
# The whole test suite from a fresh clone: Debian packages, release build, every ctest label
# (unit, reproduction, integration, multihost), then each libFuzzer target for a bounded time.
#   FLOCK_FUZZ_SECONDS (default 20) sets the time per fuzz target; 0 skips fuzzing.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
ctest --preset release --output-on-failure -j1
fuzz_s=${FLOCK_FUZZ_SECONDS:-20}
if [ "$fuzz_s" -gt 0 ] && [ -x scripts/run-fuzz.sh ]; then
  ./scripts/run-fuzz.sh "$fuzz_s"
fi
