#!/usr/bin/env bash
# Builds the two libFuzzer targets with clang (ASan + UBSan) and runs each
# from its seed corpus in fuzz/corpus. A crash fails the script and leaves
# its input in build-fuzz/crashes/<target>/; add that file to
# tests/data/fuzz_regressions/<target>/ with the fix.
#
#   bash scripts/fuzz.sh [SECONDS]        explore: SECONDS per target (default 60),
#                                         a new random seed, and a working corpus
#                                         in build-fuzz/corpus that grows run to run
#   bash scripts/fuzz.sh --runs N [SEED]  reproduce: exactly N inputs per target
#                                         from seed SEED (default 1) and the seed
#                                         corpus only, so that every run, on any
#                                         machine, tries the same inputs. CI uses
#                                         this: a gate must not pass or fail by luck.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time="${1:-60}")
fresh_corpus=0
no_aslr=()
if [ "${1:-}" = "--runs" ]; then
  [ -n "${2:-}" ] || { echo "fuzz.sh: --runs needs a count" >&2; exit 2; }
  limit=(-runs="$2" -seed="${3:-1}")
  fresh_corpus=1
  # Without address randomisation: the loader's hash tables otherwise cover
  # a few different counters from run to run, and the mutations follow.
  setarch -R true 2>/dev/null && no_aslr=(setarch -R)
fi
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOOPMMR_FUZZ=ON >/dev/null
cmake --build build-fuzz -j "$(nproc)"
for target in scenario_loader geometry_pipeline; do
  work=build-fuzz/corpus/$target
  [ "$fresh_corpus" -eq 1 ] && work=build-fuzz/corpus-reproducible/$target && rm -rf "$work"
  crashes=build-fuzz/crashes/$target
  mkdir -p "$work" "$crashes"
  dict=()
  [ -f "fuzz/$target.dict" ] && dict=(-dict="fuzz/$target.dict")
  echo "fuzz.sh: $target, ${limit[*]}"
  log=build-fuzz/$target.log
  status=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "${no_aslr[@]}" "build-fuzz/fuzz_$target" "${limit[@]}" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
    "${dict[@]}" -artifact_prefix="$crashes/" "$work" "fuzz/corpus/$target" >"$log" 2>&1 || status=$?
  grep -E "Seed:|INITED|DONE|stat::number_of_executed_units|stat::new_units_added|SUMMARY|guarantee broken|ERROR" "$log" || true
  if [ "$status" -ne 0 ] || [ -n "$(ls -A "$crashes")" ]; then
    tail -n 60 "$log" >&2
    echo "fuzz.sh: $target failed (exit $status); inputs in $crashes" >&2
    exit 1
  fi
done
echo "fuzz.sh: no crash"
