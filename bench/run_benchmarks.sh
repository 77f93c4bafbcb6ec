#!/usr/bin/env bash
# Runs every benchmark program pinned to one core, then whole-command timings,
# and writes the results under bench/results/<date>/ for docs/performance.md.
#   bench/run_benchmarks.sh [build-dir]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir="${1:-build}"
out="bench/results/$(date +%Y-%m-%d)"
mkdir -p "$out"
export LP_NUM_THREADS="${LP_NUM_THREADS:-1}"

{
  echo "date: $(date -Iseconds)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') ($(nproc) cores)"
  echo "memory: $(free -g | awk '/Mem:/ {print $2}') GiB"
  echo "os: $(. /etc/os-release && echo "$PRETTY_NAME")"
  echo "compiler: $(c++ --version | head -1)"
} > "$out/machine.txt"
cat "$out/machine.txt"

for program in "$build_dir"/bench/bench_*; do
  [ -x "$program" ] || continue
  name=$(basename "$program")
  echo "== $name (one core)"
  taskset -c 0 "$program" --benchmark_out="$out/$name.json" --benchmark_out_format=json --benchmark_counters_tabular=true
  if [ "$name" = bench_render ]; then
    echo "== $name (llvmpipe on two threads, two cores)"
    LP_NUM_THREADS=2 taskset -c 0,1 "$program" --benchmark_out="$out/${name}_2threads.json" \
      --benchmark_out_format=json --benchmark_counters_tabular=true
  fi
done

# Whole commands, median of 5 runs.
time_command() {
  local label="$1"
  shift
  local times=()
  for _ in 1 2 3 4 5; do
    local start end
    start=$(date +%s.%N)
    "$@" > /dev/null 2>&1
    end=$(date +%s.%N)
    times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.4f", b - a }')")
  done
  local median
  median=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 3p)
  printf '%-40s %8.3f s (median of 5)\n' "$label" "$median" | tee -a "$out/commands.txt"
}
: > "$out/commands.txt"
# Long commands, once each, into fresh directories.
time_once() {
  local label="$1"
  shift
  local start end
  start=$(date +%s.%N)
  "$@" > "$out/last_command.txt" 2>&1
  end=$(date +%s.%N)
  printf '%-40s %8.3f s (once)\n' "$label" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" | tee -a "$out/commands.txt"
}
tmp=$(mktemp -d)
time_command "scene make --family mall" "$build_dir/app/futureloc" scene make --family mall --seed 7 -o "$tmp/mall.glb"
time_command "scene info mall.glb" "$build_dir/app/futureloc" scene info "$tmp/mall.glb"
time_command "scene map mall.glb" "$build_dir/app/futureloc" scene map "$tmp/mall.glb" -o "$tmp/mall.png"
"$build_dir/app/futureloc" render --scene "$tmp/mall.glb" --at -20,0 --yaw 90 --pitch 10 --height 1.65 -o "$tmp/frame" > /dev/null 2>&1
time_command "stereo (SGBM), 640x480" "$build_dir/app/futureloc" stereo --left "$tmp/frame/left.png" --right "$tmp/frame/right.png" --intrinsics "$tmp/frame/camera.json" --baseline 0.1 -o "$tmp/stereo"
time_command "stereo (DP), 640x480" "$build_dir/app/futureloc" stereo --matcher dp --left "$tmp/frame/left.png" --right "$tmp/frame/right.png" --intrinsics "$tmp/frame/camera.json" --baseline 0.1 -o "$tmp/stereo_dp"
time_command "egospace from depth" "$build_dir/app/futureloc" egospace --depth "$tmp/frame/depth_mm.png" --intrinsics "$tmp/frame/camera.json" --pitch-prior 10 -o "$tmp/ego"
time_once "generate --preset tiny -j 1" "$build_dir/app/futureloc" generate --preset tiny -j 1 -o "$tmp/tiny"
time_once "generate --preset demo -j 1" "$build_dir/app/futureloc" generate --preset demo -j 1 -o "$tmp/demo1"
grep "frames/s" "$out/last_command.txt" | tee -a "$out/commands.txt"
time_once "generate --preset demo -j 2" "$build_dir/app/futureloc" generate --preset demo -j 2 -o "$tmp/demo2"
grep "frames/s" "$out/last_command.txt" | tee -a "$out/commands.txt"
time_once "generate demo --mode features -j 1" "$build_dir/app/futureloc" generate --preset demo --mode features -j 1 -o "$tmp/demof"
grep "frames/s" "$out/last_command.txt" | tee -a "$out/commands.txt"
time_once "train on the demo corpus" "$build_dir/app/futureloc" train --corpus "$tmp/demo2" -o "$tmp/model.flm"
time_command "corpus export --format futloc (tiny, 44 frames)" "$build_dir/app/futureloc" corpus export "$tmp/tiny" --format futloc -o "$tmp/tiny_futloc"
time_command "import futloc (tiny, 44 frames)" "$build_dir/app/futureloc" import futloc "$tmp/tiny_futloc" -o "$tmp/tiny_imported/manifest.jsonl" --frame-rate-hz 2
time_once "demo (the main job)" "$build_dir/app/futureloc" demo -o "$tmp/demo"
rm -rf "$tmp"
echo "== generate: external scene against a procedural family of the same size (one core)"
bench/external_scene_bench.sh "$build_dir" "$out/external_scene.txt"
echo "== generate: plausible futures against none (features mode, one core)"
bench/plausible_futures_bench.sh "$build_dir" "$out/plausible_futures.txt"
echo "results in $out"
