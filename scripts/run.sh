#!/usr/bin/env bash
# The main job: set up, build (Release) and run it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
echo "== osclab inspect: default model (course kit PUMA 560) at q = 0"
build/apps/osclab inspect --q 0 0 0 0 0 0
echo
echo "== osclab inspect: q = (0, 0, 0, 0, 90, 0) deg, moving, as JSON"
build/apps/osclab inspect --deg --q 0 0 0 0 90 0 --dq 10 -20 30 5 5 5 --json
echo
echo "== osclab run data/experiments/exp1_track.osc --out out/demo  (Lab 4 experiment 1, track)"
mkdir -p out/demo
build/apps/osclab run data/experiments/exp1_track.osc --out out/demo
echo "gather file: out/demo/exp1_track.csv ($(wc -l < out/demo/exp1_track.csv) lines) and its .json sidecar"
