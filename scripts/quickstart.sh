#!/usr/bin/env bash
# Installs what coopmmr needs, builds it (Release) and runs the built-in
# default scenario (the paper's five-robot simulation) into out/default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
# `run` (the closed loop) once it exists; the offline stage until then.
if ./build/coopmmr --help 2>/dev/null | grep -qE '^ +run +'; then
  ./build/coopmmr run --out out/default
else
  ./build/coopmmr plan paper_sim --out out/default
fi
echo "quickstart: results in out/default (open out/default/plan.svg)"
