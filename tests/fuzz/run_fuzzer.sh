#!/usr/bin/env bash
# Runs one harness: first every kept regression input once, then fuzzing for
# FUTURELOC_FUZZ_SECONDS (default 20) from the seeds, with libFuzzer's random
# seed FUTURELOC_FUZZ_SEED (default 1, so that CI explores the same inputs on
# every run; give another for a longer hunt). A crash leaves its input
# as crash-* in the working directory: fix the bug, then keep the input in
# tests/fuzz/regressions/<harness>/.
#   run_fuzzer.sh HARNESS SEEDS_DIR REGRESSIONS_DIR
set -euo pipefail
harness="$1" seeds="$2" regressions="$3"
export LP_NUM_THREADS=1 ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0}"
if compgen -G "$regressions/*" > /dev/null; then
  "$harness" -runs=1 "$regressions"/*
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$seeds"/. "$work"/
"$harness" -seed="${FUTURELOC_FUZZ_SEED:-1}" -max_total_time="${FUTURELOC_FUZZ_SECONDS:-20}" -rss_limit_mb=2048 \
  -timeout=20 -print_final_stats=1 "$work"
