#!/usr/bin/env bash
# timing_s of `coopmmr plan` as a user sees it: N fresh processes (cold
# caches each time), min / mean / max of the whole offline stage.
#   bash bench/plan_timing.sh [SCENARIO] [N]
set -euo pipefail
scenario=${1:-paper_sim}
n=${2:-20}
bin="$(dirname "$0")/../build/coopmmr"
out=$(mktemp -d)
for _ in $(seq "$n"); do
  "$bin" plan "$scenario" --out "$out" -q
  grep -o '"total": [0-9.e-]*' "$out/plan.json" | awk '{print $2}'
done | awk -v s="$scenario" -v n="$n" '
  { v = $1 * 1e3; sum += v; if (NR == 1 || v < min) min = v; if (v > max) max = v }
  END { printf "%s: whole offline stage over %d cold runs: min %.3f ms, mean %.3f ms, max %.3f ms\n", s, n, min, sum / n, max }'
rm -rf "$out"
