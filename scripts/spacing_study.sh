#!/usr/bin/env bash
# Spacing study: what moves the experiment preset's |d_avg - d_t| (the issue's target: <= 5 cm).
# Runs the MRF controller on the paper's flight scenario (5 vehicles, Tello response model) over
# the same seeds for one-value changes of the experiment preset, and prints a Markdown
# table: seeds formed, the distance error (mean and worst seed), d_avg, d_min, unsafe steps and
# order. docs/experiment-preset.md, "How the experiment preset keeps d_t", quotes its output.
#
#   bash scripts/spacing_study.sh [--seeds N] [--out DIR] [--bin DIR]
# Needs a built tree (scripts/build.sh); takes about a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."

SEEDS=20
OUT=runs/spacing-study
BIN=build/bin
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) SEEDS="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --bin) BIN="$2"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "spacing_study.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
[[ -x "$BIN/flock-experiment" ]] || { echo "spacing_study.sh: no $BIN/flock-experiment; run scripts/build.sh first" >&2; exit 2; }

# label|--set overrides (space-separated section.key=value)
VARIANTS=(
  "experiment preset as shipped|"
  "the printed pair gains (a 8, b 10)|mrf.attraction_gain=8 mrf.repulsion_gain=10"
  "pair gains x10 (80, 100)|mrf.attraction_gain=80 mrf.repulsion_gain=100"
  "pair gains x30 (240, 300)|mrf.attraction_gain=240 mrf.repulsion_gain=300"
  "the spec's neighbour rule (k followers + leader)|mrf.neighbour_rule=k-plus-leader"
  "t_p 0.3 s|mrf.horizon_s=0.3"
  "t_p 1.0 s|mrf.horizon_s=1.0"
  "the previous preset (printed gains, k + leader, t_p 0.3 s)|mrf.attraction_gain=8 mrf.repulsion_gain=10 mrf.neighbour_rule=k-plus-leader mrf.horizon_s=0.3"
  "Tello model, slow corner (lag 0.4 s, delay 0.4 s)|vehicle.time_constant_s=0.4 vehicle.delay_s=0.4"
  "Tello model, fast corner (lag 0.3 s, delay 0.2 s)|vehicle.time_constant_s=0.3 vehicle.delay_s=0.2"
  "ideal vehicle (no lag, no delay)|vehicle.kind=ideal"
)

mkdir -p "$OUT"
i=0
for v in "${VARIANTS[@]}"; do
  label="${v%%|*}"
  sets=()
  for kv in ${v#*|}; do sets+=(--set "$kv"); done
  dir="$OUT/v$i"
  rm -rf "$dir"
  "$BIN/flock-experiment" compare --scenario paper-flight --preset experiment --controllers mrf \
    --seeds "$SEEDS" --no-timing --out "$dir" "${sets[@]}" > "$dir.log" 2>&1 ||
    { echo "spacing_study.sh: '$label' failed; see $dir.log" >&2; exit 1; }
  echo "$label" > "$dir/label.txt"
  i=$((i + 1))
done

/usr/bin/python3 - "$OUT" "$i" <<'PY' | tee "$OUT/table.md"
import glob, json, os, statistics, sys
out, n = sys.argv[1], int(sys.argv[2])
print("| variant | formed | abs(d_avg - d_t) mean / worst (cm) | d_avg (m) | d_min (m) | unsafe steps (all seeds) | order | effort (m/s²) |")
print("|---|---|---|---|---|---|---|---|")
for i in range(n):
    d = os.path.join(out, "v%d" % i)
    label = open(os.path.join(d, "label.txt")).read().strip()
    runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(d, "mrf-seed*", "summary.json")))]
    err = [100 * r["distance_error_m"] for r in runs]
    print("| %s | %d/%d | %.1f / %.1f | %.3f | %.3f | %d | %.3f | %.3f |" % (
        label, sum(r["formation_time_s"] is not None for r in runs), len(runs), statistics.mean(err), max(err),
        statistics.mean(r["d_avg_mean_m"] for r in runs), min(r["d_min_m"] for r in runs),
        sum(r["unsafe_steps"] for r in runs), statistics.mean(r["order_mean"] for r in runs),
        statistics.mean(r["effort_mean_mps2"] for r in runs)))
PY
