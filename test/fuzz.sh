#!/usr/bin/env bash
# CI stage: libFuzzer on every parser (fuzz/fuzz_targets.hpp), built with clang, ASan and UBSan in the build
# directory of the sanitizer stage (build-asan, configured by test/sanitizers.sh; this script configures it the
# same way when it is missing). Each target runs a fixed number of executions (DEFAULT_RUNS below, 10^6 in
# total) from seeds derived from samples/data; the stage fails on any crash, leak, hang (> 1 s per
# input), out-of-memory or uncaught exception. A finding is written to build-asan/findings/<target>/: copy it
# to fuzz/regressions/<target>/<name> (it then runs as the ctest test fuzz_regressions_<target>) and fix it.
# Usage: bash test/fuzz.sh [target...]   (default: all). Environment: SU_JOBS, SU_FUZZ_RUNS, SU_FUZZ_SEED (libFuzzer's
# -seed; fixed by default so that CI runs the same inputs every time: another seed explores others), SU_FUZZ_TIMEOUT
# (seconds per input, default 1; libFuzzer measures wall time, so a heavily loaded machine needs more).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${SU_JOBS:-$(nproc)}"
# Executions per target, 10^6 in total: the file readers (a scratch file and OpenCV's FileStorage per input) run
# ~40x slower than the CSV and option parsers, so they get fewer. SU_FUZZ_RUNS sets one count for all.
declare -A DEFAULT_RUNS=([calibration]=10000 [covariance]=10000 [csvTable]=490000 [options]=490000)
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(calibration covariance csvTable options)
B=build-asan
source <(sed -n '/^configure_and_build()/,/^}/p; /^ASAN_FLAGS=/p' test/sanitizers.sh)
[ -f "$B/CMakeCache.txt" ] || configure_and_build "$B" "$ASAN_FLAGS" "-fsanitize=address,undefined" \
  opencv_stereo_uncertainty -DSU_BUILD_FUZZERS=ON
cmake --build "$B" -j"$JOBS" --target "${TARGETS[@]/#/fuzz_}"

# Seed corpora: the calibration and covariance files of samples/data and their XML and JSON twins in
# fuzz/seeds/calibration (written from them by writeCalibration() and cv::FileStorage), each with a leading byte
# that picks the file's extension (0 .yml, 1 .xml, 2 .json: kExtensions in fuzz/fuzz_targets.cpp), and the
# stereo_calib pairs joined at a 0xFF byte, as the targets read them; fuzz/seeds for the others.
D=samples/data
S=fuzz/seeds/calibration
seed() {  # TARGET NAME FILE [FILE2]: the extension byte from FILE's suffix
  local dir="$B/corpus/$1" name="$2" lead='\0'; shift 2
  case "$1" in *.xml) lead='\1' ;; *.json) lead='\2' ;; esac
  mkdir -p "$dir"
  { printf "$lead"; cat "$1"; [ $# -lt 2 ] || { printf '\377'; cat "$2"; }; } >"$dir/$name"
}
for t in "${TARGETS[@]}"; do rm -rf "$B/corpus/$t" "$B/findings/$t"; done
for f in "$D"/*.yml "$S"/*.xml "$S"/*.json; do
  n="$(basename "$f" | tr . _)"
  seed calibration "$n" "$f"
  seed covariance "$n" "$f"
done
seed calibration stereo_calib_pair "$D/stereo_calib_intrinsics.yml" "$D/stereo_calib_extrinsics.yml"
seed calibration paper_rig_pair "$D/paper_rig_intrinsics.yml" "$D/paper_rig_extrinsics.yml"
for e in xml json; do
  seed calibration "stereo_calib_pair_$e" "$S/stereo_calib_intrinsics.$e" "$S/stereo_calib_extrinsics.$e"
done
for t in csvTable options; do mkdir -p "$B/corpus/$t"; cp fuzz/seeds/$t/* "$B/corpus/$t/"; done

status=0
total=0
export TMPDIR="${TMPDIR:-/tmp}"
for t in "${TARGETS[@]}"; do
  mkdir -p "$B/findings/$t"
  t0=$(date +%s)
  rc=0
  ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$B/bin/fuzz_$t" -runs="${SU_FUZZ_RUNS:-${DEFAULT_RUNS[$t]}}" -timeout="${SU_FUZZ_TIMEOUT:-1}" \
      -seed="${SU_FUZZ_SEED:-20261216}" -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
      -artifact_prefix="$B/findings/$t/" "$B/corpus/$t" fuzz/regressions/$t >"$B/fuzz_$t.log" 2>&1 || rc=$?
  done_runs=$(grep -oE '^stat::number_of_executed_units: *[0-9]+' "$B/fuzz_$t.log" | grep -oE '[0-9]+$' || echo 0)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$B/fuzz_$t.log" | tail -1 || true)
  total=$((total + done_runs))
  if [ "$rc" -ne 0 ] || ls "$B/findings/$t"/* >/dev/null 2>&1; then
    echo "fuzz: $t FAILED (exit $rc) after $done_runs executions; findings in $B/findings/$t:"
    grep -E 'ERROR|SUMMARY|uncaught|timeout|deadly' "$B/fuzz_$t.log" | head -5
    status=1
  else
    echo "fuzz: $t ok, $done_runs executions, $cov, $(( $(date +%s) - t0 )) s"
  fi
done
echo "fuzz: $total executions in total"
exit $status
