#!/usr/bin/env bash
# Runs one harness: first every kept regression input once, then fuzzing from
# the seeds for RUNS executions (FUTURELOC_FUZZ_RUNS overrides it; 0 means no
# limit) or FUTURELOC_FUZZ_SECONDS (default 60), whichever ends first, with
# libFuzzer's random seed FUTURELOC_FUZZ_SEED (default 1). A count of runs,
# not a time, bounds CI's run so that it explores the same inputs on every
# machine however fast it is; the time only caps a slow machine. Give another
# seed and FUTURELOC_FUZZ_RUNS=0 for a longer hunt. A crash leaves its input
# as crash-* in the working directory: fix the bug, then keep the input in
# tests/fuzz/regressions/<harness>/.
#   run_fuzzer.sh HARNESS SEEDS_DIR REGRESSIONS_DIR RUNS
set -euo pipefail
harness="$1" seeds="$2" regressions="$3" runs="${FUTURELOC_FUZZ_RUNS:-$4}"
export LP_NUM_THREADS=1 ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0}"
if compgen -G "$regressions/*" > /dev/null; then
  "$harness" -runs=1 "$regressions"/*
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$seeds"/. "$work"/
limit=()
if [ "$runs" != 0 ]; then limit=(-runs="$runs"); fi
"$harness" -seed="${FUTURELOC_FUZZ_SEED:-1}" "${limit[@]}" -max_total_time="${FUTURELOC_FUZZ_SECONDS:-60}" \
  -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 "$work"
