#!/usr/bin/env bash
# timing_s of `coopmmr plan` as a user sees it: N fresh processes (cold
# caches each time), min / median / mean / max of the whole offline stage.
#   bash bench/plan_timing.sh [SCENARIO] [N]
set -euo pipefail
scenario=${1:-paper_sim}
n=${2:-20}
bin=${COOPMMR:-"$(dirname "$0")/../build/coopmmr"}
out=$(mktemp -d)
for _ in $(seq "$n"); do
  "$bin" plan "$scenario" --out "$out" -q
  grep -o '"total": [0-9.e-]*' "$out/plan.json" | awk '{print $2}'
done | sort -g | awk -v s="$scenario" -v n="$n" '
  { v[NR] = $1 * 1e3; sum += v[NR] }
  END {
    median = (n % 2) ? v[(n + 1) / 2] : 0.5 * (v[n / 2] + v[n / 2 + 1])
    printf "%s: whole offline stage over %d cold runs: min %.3f ms, median %.3f ms, mean %.3f ms, max %.3f ms\n", s, n, v[1], median, sum / n, v[n]
  }'
rm -rf "$out"
