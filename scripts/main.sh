#!/usr/bin/env bash
# The main job from a fresh clone: Debian packages, release build, the paper reproduction
# (MRF vs Vásárhelyi over 10 seeds, for paper-tuned and paper-literal, with plots), the paper's
# flight experiment on the Tello response model (experiment preset, 10 seeds), then a 7-vehicle
# DDS swarm of separate processes on this host. Results land in runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
out=${FLOCK_RUN_DIR:-runs}
mkdir -p "$out"
echo "== Paper reproduction: paper-tuned, 10 seeds =="
build/bin/flock-experiment compare --scenario paper-sim --preset paper-tuned --seeds 10 --plot --out "$out/paper-tuned"
echo "== Paper reproduction: paper-literal (the table as printed), 10 seeds =="
build/bin/flock-experiment compare --scenario paper-sim --preset paper-literal --seeds 10 --plot --out "$out/paper-literal"
echo "== Paper's flight experiment: experiment preset on the Tello response model, 10 seeds =="
build/bin/flock-experiment compare --scenario paper-flight --preset experiment --seeds 10 --controllers mrf --plot --out "$out/experiment"
if [ -x build/bin/flock-swarm ]; then
  echo "== DDS swarm: sim + leader + 6 agents as separate processes, 60 s =="
  build/bin/flock-swarm --vehicles 7 --preset paper-tuned --duration 60 --out "$out/swarm"
fi
echo "Results: $out/paper-tuned/comparison.md, $out/paper-literal/comparison.md, $out/experiment/comparison.md, plots in each run folder"
