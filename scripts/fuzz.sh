#!/usr/bin/env bash
# Builds the two libFuzzer targets with clang (ASan + UBSan) and runs each
# for SECONDS (default 60) from its seed corpus in fuzz/corpus. A crash
# fails the script and leaves its input in build-fuzz/crashes/<target>/;
# add that file to tests/data/fuzz_regressions/<target>/ with the fix.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOOPMMR_FUZZ=ON >/dev/null
cmake --build build-fuzz -j "$(nproc)"
for target in scenario_loader geometry_pipeline; do
  work=build-fuzz/corpus/$target
  crashes=build-fuzz/crashes/$target
  mkdir -p "$work" "$crashes"
  dict=()
  [ -f "fuzz/$target.dict" ] && dict=(-dict="fuzz/$target.dict")
  echo "fuzz.sh: $target for $seconds s"
  log=build-fuzz/$target.log
  status=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "build-fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
    "${dict[@]}" -artifact_prefix="$crashes/" "$work" "fuzz/corpus/$target" >"$log" 2>&1 || status=$?
  grep -E "INITED|DONE|stat::number_of_executed_units|stat::new_units_added|SUMMARY|guarantee broken|ERROR" "$log" || true
  if [ "$status" -ne 0 ] || [ -n "$(ls -A "$crashes")" ]; then
    tail -n 60 "$log" >&2
    echo "fuzz.sh: $target failed (exit $status); inputs in $crashes" >&2
    exit 1
  fi
done
echo "fuzz.sh: no crash"
