#!/usr/bin/env bash
# Benchmarks (numbers, not pass/fail): one controller step for the paper's 2-D case and a 3-D
# case, and the in-process runner's real-time factor, pinned to one core, 5 repetitions,
# medians reported, the same steps in a portable build, the batch runner at scale, then the DDS
# system benchmark: plain at 7, 20, 50 and 100 vehicles; with spatial partitions off and with
# 2 m cells (traffic per agent against N); with and without DDS-Security at 7 and 20 (UDP only).
# Writes into tests/bench/results/ (docs/performance.md and docs/security.md quote them):
# controller.json and controller_portable_*.json (Google Benchmark JSON), runner_scale.json,
# system_bench.json, system_bench_cells_off.json, system_bench_cells_2m.json,
# system_bench_udp.json, system_bench_secure.json, system_bench_shm.json and secure_soak.json. About
# 55 min on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
OUT=tests/bench/results
mkdir -p "$OUT"
pin=()
command -v taskset >/dev/null && pin=(taskset -c "$(( $(nproc) - 1 ))")
"${pin[@]}" build/bin/bench_controller --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out=$OUT/controller.json --benchmark_out_format=json
# The portable build (FLOCK_NATIVE=OFF, as docker/Dockerfile) in build-portable/: its step at the
# level it picks at run time and at each level it holds (docs/performance.md, "Portable builds").
cmake -S . -B build-portable -DCMAKE_BUILD_TYPE=Release -DFLOCK_NATIVE=OFF -DFLOCK_WITH_DDS=OFF \
  -DFLOCK_BUILD_TESTS=OFF >/dev/null
cmake --build build-portable -j"$(nproc)" --target bench_controller
for isa in chosen default x86-64-v3 x86-64-v4; do
  env_isa=()
  [[ $isa != chosen ]] && env_isa=(env FLOCK_MRF_ISA="$isa")
  "${env_isa[@]}" "${pin[@]}" build-portable/bin/bench_controller --benchmark_filter=MrfStep --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_out="$OUT/controller_portable_$isa.json" \
    --benchmark_out_format=json
done
# The batch runner at 7, 100, 1000 and 10 000 vehicles on 1 and 2 threads (not pinned: it
# spreads over the cores), medians of 3 (docs/performance.md, "The batch runner at scale").
build/bin/bench_runner_scale --repetitions 3 --out $OUT/runner_scale.json
# The DDS system benchmark: 7, 20, 50 and 100 vehicles as separate processes, 30 s each.
bench=(/usr/bin/python3 tests/bench/system_bench.py build/bin)
"${bench[@]}" --out "$OUT/system_bench.json"
# Traffic per agent against N: spatial partitions off, and 2 m cells, at a fixed start density
# (box 2.7·√N m: 12 m at 20 vehicles) (docs/swarm.md, "Spatial partitions").
"${bench[@]}" --duration 20 --box-per-sqrt-n 2.7 --set dds.cell_size_m=0 --out "$OUT/system_bench_cells_off.json"
"${bench[@]}" --duration 20 --box-per-sqrt-n 2.7 --set dds.cell_size_m=2 --out "$OUT/system_bench_cells_2m.json"
# The cost of DDS-Security (docs/security.md, "Cost"): the same swarm on UDP only, plain and secure.
"${bench[@]}" --sizes 7 20 --udp-only --out "$OUT/system_bench_udp.json"
"${bench[@]}" --sizes 7 20 --secure --out "$OUT/system_bench_secure.json"
# The shm profile (shared memory only: each local sample sent once, not over SHM and UDP both).
"${bench[@]}" --sizes 7 20 --shm --out "$OUT/system_bench_shm.json"
# Secure starts and restarts under load (docs/security.md, "Soak"): 20 secure 7-vehicle starts with
# every process at once and two busy loops, then 10 simultaneous restarts of two agents in flight.
/usr/bin/python3 tests/bench/secure_soak.py build/bin --out "$OUT/secure_soak.json"
