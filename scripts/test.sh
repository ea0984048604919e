#!/usr/bin/env bash
# Builds and runs the whole test suite: the Release build, then the same
# tests under AddressSanitizer + UndefinedBehaviorSanitizer (on fewer
# generated maps and stress cases, as sanitized code runs ~5x slower).
#   bash scripts/test.sh            both
#   COOPMMR_SKIP_SANITIZE=1 bash scripts/test.sh   Release only
#   COOPMMR_SKIP_FUZZ=1 ...                        without the fuzz runs
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
# Each phase's wall time goes to the log, so CI's minutes can be accounted for.
started=$SECONDS
phase() { echo "test.sh: $1 done at $((SECONDS - started)) s"; }

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
phase "Release build"
# In CI a missing browser is a failure, not a skipped test.
COOPMMR_REQUIRE_BROWSER=1 ctest --test-dir build --output-on-failure -j "$jobs"
phase "Release tests"

# libFuzzer on the scenario loader and the geometry pipeline, about a minute
# each: a fixed number of inputs from a fixed seed, so the gate is the same
# on every run (a time limit and a random seed once failed CI on an input no
# other run had tried; exploring is `bash scripts/fuzz.sh SECONDS`).
if [ "${COOPMMR_SKIP_FUZZ:-0}" != 1 ]; then
  bash scripts/fuzz.sh --runs "${COOPMMR_FUZZ_RUNS:-50000}" "${COOPMMR_FUZZ_SEED:-1}"
  phase "fuzzing"
fi

if [ "${COOPMMR_SKIP_SANITIZE:-0}" != 1 ]; then
  # -O1 -g1 (line tables: the reports still name file and line): half the
  # compile time of -O2 -g (horizon_nlp.cpp: 125 s of CPU against 246 s),
  # and the build was CI's longest phase.
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DCOOPMMR_SANITIZE=ON -DCOOPMMR_BUILD_BENCH=OFF -DCOOPMMR_BUILD_PYTHON=OFF
  cmake --build build-sanitize -j "$jobs"
  phase "sanitizer build"
  # The closed-loop stress shards stay in the Release pass: under ASan they
  # are the same code paths as the short closed-loop tests, ~5x slower.
  COOPMMR_TEST_MAPS=300 COOPMMR_STANDING_SAMPLES=6 COOPMMR_SKIP_SLOW_FAILURE_PATHS=1 COOPMMR_TEST_SCENARIO_RUNS=fast COOPMMR_STRESS_PLANS=60 COOPMMR_STRESS_RUNS=4 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -E "StressRunShard"
  phase "sanitizer tests"
fi
