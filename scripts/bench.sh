#!/usr/bin/env bash
# Benchmarks (numbers, not pass/fail): one controller step for the paper's 2-D case and a 3-D
# case, and the in-process runner's real-time factor, pinned to one core, 5 repetitions,
# medians reported, the same steps in a portable build, the batch runner at scale, then the DDS
# system benchmark. Writes runs/bench/controller.json and controller_portable_*.json (Google
# Benchmark JSON), runs/bench/runner_scale.json and
# runs/bench/system_bench.json.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p runs/bench
pin=()
command -v taskset >/dev/null && pin=(taskset -c "$(( $(nproc) - 1 ))")
"${pin[@]}" build/bin/bench_controller --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out=runs/bench/controller.json --benchmark_out_format=json
# The portable build (FLOCK_NATIVE=OFF, as docker/Dockerfile) in build-portable/: its step at the
# level it picks at run time and at each level it holds (docs/performance.md, "Portable builds").
cmake -S . -B build-portable -DCMAKE_BUILD_TYPE=Release -DFLOCK_NATIVE=OFF -DFLOCK_WITH_DDS=OFF \
  -DFLOCK_BUILD_TESTS=OFF >/dev/null
cmake --build build-portable -j"$(nproc)" --target bench_controller
for isa in chosen default x86-64-v3 x86-64-v4; do
  env_isa=()
  [[ $isa != chosen ]] && env_isa=(env FLOCK_MRF_ISA="$isa")
  "${env_isa[@]}" "${pin[@]}" build-portable/bin/bench_controller --benchmark_filter=MrfStep --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_out="runs/bench/controller_portable_$isa.json" \
    --benchmark_out_format=json
done
# The batch runner at 7, 100, 1000 and 10 000 vehicles on 1 and 2 threads (not pinned: it
# spreads over the cores), medians of 3 (docs/performance.md, "The batch runner at scale").
build/bin/bench_runner_scale --repetitions 3 --out runs/bench/runner_scale.json
# The DDS system benchmark: 7, 20, 50 and 100 vehicles as separate processes, 30 s each.
/usr/bin/python3 tests/bench/system_bench.py build/bin --out runs/bench/system_bench.json
