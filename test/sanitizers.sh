#!/usr/bin/env bash
# CI stage: the unit-test suite under sanitizers, each in a build directory of its own (clang 14, Debian's
# libclang-rt-14-dev). Any report fails the stage (halt_on_error, -fno-sanitize-recover).
#   asan   the whole unit suite and the fuzz regression inputs with AddressSanitizer + LeakSanitizer +
#          UndefinedBehaviorSanitizer
#   tsan   ThreadSanitizer on the parallel paths: batch triangulation and propagation, Monte Carlo, the
#          unscented transform's sigma points, sweep-like batches (their tests run with 4 OpenCV threads)
# Usage: bash test/sanitizers.sh [asan|tsan|all]   (default all). Build dirs: build-asan, build-tsan.
# Environment: SU_JOBS (parallel build and test jobs, default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${SU_JOBS:-$(nproc)}"
WHICH="${1:-all}"

configure_and_build() {  # DIR COMPILE-FLAGS LINK-FLAGS TARGETS CMAKE-ARGS...
  local dir="$1" flags="$2" link="$3" targets="$4"; shift 4
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="$link" \
    -DCMAKE_SHARED_LINKER_FLAGS="$link" -DSU_WERROR=OFF -DSU_BUILD_BENCHMARKS=OFF \
    -DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v ccache || true)" "$@" >/dev/null
  cmake --build "$dir" -j"$JOBS" --target $targets
}

# build-asan also holds the fuzzers (test/fuzz.sh): the same instrumented library, built once.
ASAN_FLAGS="-O1 -gline-tables-only -fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=fuzzer-no-link"

stage() {  # NAME then the command; prints its time
  local name="$1" t0; shift
  t0=$(date +%s)
  "$@"
  echo "sanitizers: $name took $(( $(date +%s) - t0 )) s"
}

run_asan() {
  configure_and_build build-asan "$ASAN_FLAGS" "-fsanitize=address,undefined" \
    "opencv_test_stereo_uncertainty test_hot_path_allocations" -DSU_BUILD_FUZZERS=ON
  cmake --build build-asan -j"$JOBS" --target fuzz_replay_calibration fuzz_replay_covariance fuzz_replay_csvTable \
    fuzz_replay_options
  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-asan -L "unit|fuzz" -j"$JOBS" --output-on-failure --timeout 1200
}

# The tests of the parallel paths (parallel_for_ over points, samples, sigma points, batch rows).
TSAN_TESTS='Batch|batch|MonteCarlo|Parallel|parallel|ThreadCount|threadCount|triangulate|Unscented'

run_tsan() {
  # Not test_hot_path_allocations: TSan's runtime owns operator new, which that binary replaces.
  configure_and_build build-tsan "-O1 -gline-tables-only -fsanitize=thread" "-fsanitize=thread" \
    opencv_test_stereo_uncertainty
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 OPENCV_FOR_THREADS_NUM=4 \
    ctest --test-dir build-tsan -L unit -j"$JOBS" --output-on-failure --timeout 1200 \
      -R "$TSAN_TESTS"
}

case "$WHICH" in
  asan) stage asan run_asan ;;
  tsan) stage tsan run_tsan ;;
  all) stage asan run_asan; stage tsan run_tsan ;;
  *) echo "usage: bash test/sanitizers.sh [asan|tsan|all]" >&2; exit 2 ;;
esac
