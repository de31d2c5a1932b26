#!/usr/bin/env bash
# Benchmarks (numbers, not pass/fail): one controller step for the paper's 2-D case and a 3-D
# case, and the in-process runner's real-time factor, pinned to one core, 5 repetitions,
# medians reported. Writes runs/bench/controller.json (Google Benchmark JSON).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p runs/bench
pin=()
command -v taskset >/dev/null && pin=(taskset -c "$(( $(nproc) - 1 ))")
"${pin[@]}" build/bin/bench_controller --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out=runs/bench/controller.json --benchmark_out_format=json
if [ -x tests/bench/system_bench.sh ]; then
  tests/bench/system_bench.sh runs/bench
fi
