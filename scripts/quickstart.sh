#!/usr/bin/env bash
# Installs what coopmmr needs, builds it (Release), runs the built-in default
# scenario (the paper's five-robot simulation) into out/default and checks
# the run with the independent verifier.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
status=0
./build/coopmmr run --out out/default || status=$?
./build/coopmmr verify paper_sim out/default || status=$?
echo "quickstart: results in out/default: open out/default/report.html in a browser (also plan.svg, trajectory.csv, summary.json)"
exit "$status"
