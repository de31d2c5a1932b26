#!/usr/bin/env bash
# Benchmarks (numbers, not pass/fail): one controller step for the paper's 2-D case and a 3-D
# case, and the in-process runner's real-time factor, pinned to one core, 5 repetitions,
# medians reported, the batch runner at scale, then the DDS system benchmark. Writes
# runs/bench/controller.json (Google Benchmark JSON), runs/bench/runner_scale.json and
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
# The batch runner at 7, 100, 1000 and 10 000 vehicles on 1 and 2 threads (not pinned: it
# spreads over the cores), medians of 3 (docs/performance.md, "The batch runner at scale").
build/bin/bench_runner_scale --repetitions 3 --out runs/bench/runner_scale.json
# The DDS system benchmark: 7, 20 and 50 vehicles as separate processes, 30 s each.
/usr/bin/python3 tests/bench/system_bench.py build/bin --out runs/bench/system_bench.json
