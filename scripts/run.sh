#!/usr/bin/env bash
# The main job: set up, build (Release) and run the Lab 4 study; the report lands in out/lab4/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --main
build/apps/study_lab4 --out out/lab4
echo "open out/lab4/report.html (or out/lab4/report.md)"
