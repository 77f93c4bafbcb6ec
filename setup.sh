#!/usr/bin/env bash
# futureloc setup: installs the Debian 12 packages the project needs (with
# apt-get, as root or through sudo), builds in Release, then runs a job.
#
#   ./setup.sh demo     install, build, run the main job on the built-in default
#   ./setup.sh test     install, build, run the whole test suite, then check and lint below
#   ./setup.sh check    the second build (clang, ASan + UBSan + leaks, fuzzers) and its runs
#   ./setup.sh lint     cppcheck and clang-tidy on the project's code (tests/lint/run.sh)
#   ./setup.sh build    install and build only
#   ./setup.sh bench    install, build, run the benchmarks (bench/run_benchmarks.sh)
#
# Safe to rerun: packages already present are not reinstalled and the build
# is incremental. Environment: BUILD_DIR (default build), JOBS (default: all
# cores), DEMO_DIR (default futureloc-demo), CHECK_BUILD_DIR (default
# build-check), FUTURELOC_FUZZ_RUNS (executions per fuzzer; default set per
# harness in tests/fuzz/CMakeLists.txt), FUTURELOC_FUZZ_SECONDS (cap, default 60),
# FUTURELOC_LINT_SCOPE (sources or everything; default sources).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")"
job="${1:-demo}"
build_dir="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

# Three lists (docs/install.md): what the program needs to run, what building
# it needs on top, and the tools for the tests and static checks. `demo` and
# `build` install the first two; `test`, `check`, `lint` and `bench` all
# three. Nothing needs root when the packages are already there.
runtime_packages=(
  # the shared libraries the program loads (what the .deb's Depends names)
  libbullet3.24 libassimp5 libosmesa6 libegl1 libegl-mesa0 libgl1-mesa-dri
  libopencv-core406 libopencv-imgproc406 libopencv-calib3d406 libompl16
  libyaml-cpp0.7 libpugixml1v5 libfmt9 libpng16-16 libjpeg62-turbo libopenexr-3-1-30 libxxhash0 libdeflate0
)
build_packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # the libraries of the design: Bullet, assimp, OSMesa/EGL, Eigen, OpenCV, OMPL
  libbullet-dev libassimp-dev libosmesa6-dev libegl-dev libgl-dev
  libeigen3-dev libopencv-dev libompl-dev
  # OMPL's CMake config links these four, which libompl-dev does not pull in
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  # small libraries
  libcli11-dev libyaml-cpp-dev libpugixml-dev libfmt-dev libpng-dev libjpeg62-turbo-dev libopenexr-dev
  libxxhash-dev libdeflate-dev nlohmann-json3-dev
  # the Debian package (cpack -G DEB computes its dependencies with dpkg-shlibdeps)
  dpkg-dev
)
test_packages=(
  # tests and benchmarks; nanoflann and hnswlib only for the retrieval benchmark's comparison
  libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev libhnswlib-dev
  # the sanitizer and fuzzing build (./setup.sh check): clang, libFuzzer
  clang libclang-rt-14-dev
  # static checks (./setup.sh lint)
  clang-tidy cppcheck
  # the corpus read without futureloc (tests/eval/read_corpus.py, the docs/dataset.md snippet)
  python3-numpy python3-pandas python3-opencv python3-xxhash
  # the Python package (python/, docs/python.md): pybind11 bindings, their tests, the PyTorch Dataset
  # and the learned baseline (examples/learned_baseline.py)
  python3-dev pybind11-dev python3-pytest python3-torch
)

case "$job" in
  demo | build) packages=("${runtime_packages[@]}" "${build_packages[@]}") ;;
  *) packages=("${runtime_packages[@]}" "${build_packages[@]}" "${test_packages[@]}") ;;
esac

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
  if [ "$(id -u)" -eq 0 ]; then
    as_root=()
  elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "setup: error: need root (or sudo) to install: ${missing[*]}" >&2
    echo "setup: (with those packages installed, setup needs no root)" >&2
    exit 1
  fi
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# The test suite and benchmarks are built when their tools are installed
# (always for test, check, lint and bench; for demo and build only if they
# were there already).
with_tests=ON
for package in "${test_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    with_tests=OFF
  fi
done
configure_options=(-DFUTURELOC_BUILD_TESTS="$with_tests" -DFUTURELOC_BUILD_BENCH="$with_tests")

echo "setup: building in ${build_dir} (Release, ${jobs} jobs)" >&2
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${configure_options[@]}" >&2
cmake --build "$build_dir" -j "$jobs" >&2

# llvmpipe's thread count is fixed so that renders repeat byte for byte.
export LP_NUM_THREADS="${LP_NUM_THREADS:-1}"

# The second build: clang with AddressSanitizer, UndefinedBehaviorSanitizer
# and the libFuzzer harnesses (docs/reliability.md). Under the sanitizers it
# runs the library tests (core, predictor, scenes, render, sim, eval) except
# eval/evaluation (2.3 minutes under ASan, for CI's time) and render/golden
# (its images were committed from the GCC build, and clang's floating point
# places procedural props differently), and of the command-line tests
# app/bad_input and app/numerical_faults (every entry point on bad input,
# with the sanitized program). The others run in the first build only:
# app/cli and app/generate for time (the demo, 20 kills), app/memory because
# ASan's shadow memory is not the program's, app/predictor_commands and
# regression/* because their synthetic data differ under clang. Then every
# fuzzer for its fixed number of executions (about 20 to 35 s each). The
# install tests (install/*) run in the first build only: a consumer built
# without the sanitizers cannot link the sanitized libraries; so do the Python
# tests (python/*): Debian's python3 cannot load a sanitized extension.
# Its debug information is line tables only: all that the sanitizers' reports
# need (function, file and line of every frame, inlined ones too). Full
# debug information made this build 4.5 GB (each test program about 100 MB),
# more than a CI machine's disk may hold beside the first build.
check_dir="${CHECK_BUILD_DIR:-build-check}"
run_check() {
  echo "setup: building in ${check_dir} (clang, ASan + UBSan + LSan, fuzzers)" >&2
  CC=clang CXX=clang++ cmake -S . -B "$check_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
    -DFUTURELOC_SANITIZE=ON -DFUTURELOC_FUZZ=ON -DFUTURELOC_BUILD_BENCH=OFF >&2
  cmake --build "$check_dir" -j "$jobs" >&2
  # Leaks are errors, except those inside the libraries listed (with the
  # reason) in tests/sanitizers/lsan.supp.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$(pwd)/tests/sanitizers/lsan.supp:print_suppressions=0}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  ctest --test-dir "$check_dir" -j "$jobs" --output-on-failure -LE fuzz \
    -E '^(app/(cli|generate|memory|predictor_commands)|regression/.*|eval/evaluation|render/golden|install/.*|python/.*)$'
  ctest --test-dir "$check_dir" -j "$jobs" --output-on-failure -L fuzz
}

# Static checks: cppcheck on everything, clang-tidy on the library and
# program sources (FUTURELOC_LINT_SCOPE=everything adds tests and benchmarks).
run_lint() {
  tests/lint/run.sh "$build_dir" all "${FUTURELOC_LINT_SCOPE:-sources}"
}

case "$job" in
  demo)
    exec "$build_dir/app/futureloc" demo -o "${DEMO_DIR:-futureloc-demo}"
    ;;
  test)
    ctest --test-dir "$build_dir" -j "$jobs" --output-on-failure
    run_check
    run_lint
    ;;
  check)
    run_check
    ;;
  lint)
    run_lint
    ;;
  build)
    ;;
  bench)
    exec bench/run_benchmarks.sh "$build_dir"
    ;;
  *)
    echo "setup: error: unknown job '$job' (use demo, test, check, lint, build or bench)" >&2
    exit 2
    ;;
esac
