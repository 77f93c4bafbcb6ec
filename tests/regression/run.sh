#!/usr/bin/env bash
# CI regression on rendered scenes: generate the tiny corpus, evaluate it, and
# compare its key metrics with tests/regression/expected_metrics.json.
#   tests/regression/run.sh FUTURELOC_BINARY            check (CTest: regression/metrics)
#   tests/regression/run.sh FUTURELOC_BINARY --update   rewrite the expected values
# A drop prints one line per metric: its name, the expected value and the value seen.
# Tolerance 0.1: about two of the 22 test frames, so that llvmpipe on another
# CPU (its JIT picks other vector instructions) does not fail the check while
# a broken method does.
# The renderer's golden images are the other half of the check (CTest label
# "regression": ctest -L regression; update with FUTURELOC_UPDATE_GOLDENS=1).
set -euo pipefail
binary="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
expected="$here/expected_metrics.json"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export LP_NUM_THREADS=1
"$binary" -q generate --preset tiny -j 2 -o "$work/corpus" > /dev/null
if [ "${2:-}" = "--update" ]; then
  "$binary" -q eval --corpus "$work/corpus" -o "$work/report" --write-expected "$expected" --tolerance 0.1
  echo "updated $expected: review the diff (git diff $expected) and commit it"
else
  "$binary" -q eval --corpus "$work/corpus" -o "$work/report" --expected "$expected"
fi
