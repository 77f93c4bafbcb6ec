#!/usr/bin/env bash
# The cost of plausible futures in `generate`, against the same corpus
# without them, in the same run (docs/performance.md, issue 19): the demo
# preset in features mode, one core, alternating twice each so that the
# machine's load falls on both alike. Target: the futures stage under 25%
# of features-mode generation time per frame.
#   bench/plausible_futures_bench.sh [build-dir] [output-file]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir="${1:-build}"
result="${2:-/dev/stdout}"
futureloc="$build_dir/app/futureloc"
export LP_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

printf 'mode: features\nfutures_count: 8\n' > "$tmp/with.yaml"
printf 'mode: features\nfutures_count: 0\n' > "$tmp/without.yaml"
{
  for round in 1 2; do
    for kind in with without; do
      taskset -c 0 "$futureloc" generate --preset demo --config "$tmp/$kind.yaml" -j 1 -o "$tmp/$kind-$round" \
        > "$tmp/out.txt" 2> /dev/null
      echo "$kind futures, round $round: $(head -1 "$tmp/out.txt" | cut -d, -f1-2), $(sed -n 1p "$tmp/out.txt" | grep -o '[0-9]* KB per frame')"
      echo "    $(grep 'frames/s' "$tmp/out.txt")"
    done
  done
  # Size of the sets: the manifest's bytes per frame with and without.
  with_bytes=$(wc -c < "$tmp/with-1/manifest.jsonl")
  without_bytes=$(wc -c < "$tmp/without-1/manifest.jsonl")
  frames=$(wc -l < "$tmp/with-1/manifest.jsonl")
  echo "record bytes per frame: $((with_bytes / frames)) with futures, $((without_bytes / frames)) without"
} | tee "$result"
