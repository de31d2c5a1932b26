#!/usr/bin/env bash
# The whole test suite from a fresh clone: Debian packages, release build, every ctest label
# (unit, reproduction, integration, multihost), the bridges' tests under ASan + UBSan, then each
# libFuzzer target for a bounded time.
#   FLOCK_FUZZ_SECONDS (default 20) sets the time per fuzz target; 0 skips fuzzing.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
ctest --preset release --output-on-failure -j1
# The bridges' tests again under AddressSanitizer + UBSan (debug preset, bridge targets only:
# the Tello/NatNet unit and loopback tests and both bridge binaries over DDS).
cmake --preset debug >/dev/null
asan_targets=(flock_test_tello flock_test_natnet flock_test_bridges_loopback flock_test_bridges_dds)
cmake --build --preset debug --target "${asan_targets[@]}"
for t in "${asan_targets[@]}"; do
  ASAN_OPTIONS=new_delete_type_mismatch=0:halt_on_error=1 "build-debug/bin/$t"
done
fuzz_s=${FLOCK_FUZZ_SECONDS:-20}
if [ "$fuzz_s" -gt 0 ] && [ -x scripts/run-fuzz.sh ]; then
  ./scripts/run-fuzz.sh "$fuzz_s"
fi
