#!/usr/bin/env bash
# The contrib-build check: builds the stereo_uncertainty module inside an OpenCV 4.6 source build
# (-DOPENCV_EXTRA_MODULES_PATH=<repo>/modules), as a user of opencv_contrib would, then runs its C++ tests
# against opencv_ts and its Python test against the cv2 of that build.
#
# Why: that build compiles with hidden visibility and OpenCV's own flags, so it proves every public symbol
# is exported, and it runs OpenCV's Python binding generator over our public headers.
#
# Usage (as root, on Debian 12): bash test/contrib_build.sh [--prepare]
#   --prepare  stop after building OpenCV's own modules (core, calib3d, ts and their dependencies), so that
#              a later full run only has to build this module.
# Environment:
#   SU_CONTRIB_WORK   cache directory, outside the repository (default /tmp/su-contrib): the OpenCV source
#                     (downloaded once, ~128 MB) and the OpenCV build, whose object files later runs reuse.
#   SU_CONTRIB_JOBS   parallel build jobs (default 2).
# Needs network access to Debian's package mirror only the first time (or when packages are missing).
set -euo pipefail

# The whole script is one function, read by bash before it runs: editing or updating the file during a run
# (a git pull, say) cannot change what the running script does.
main() {
  REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  WORK=${SU_CONTRIB_WORK:-/tmp/su-contrib}
  JOBS=${SU_CONTRIB_JOBS:-2}
  SUITE=bookworm          # the Debian release whose OpenCV (4.6.0+dfsg) we build
  PYTHON=/usr/bin/python3 # Debian's Python, the one python3-numpy is installed for
  PREPARE_ONLY=0
  for arg in "$@"; do
    case "$arg" in
      --prepare) PREPARE_ONLY=1 ;;
      -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
      *) echo "contrib_build.sh: unknown argument '$arg' (try --help)" >&2; exit 2 ;;
    esac
  done

  WORK=$(realpath -m "$WORK")  # absolute: the steps below run from other directories
  case "$WORK/" in "$(realpath "$REPO")"/*)
    echo "contrib_build.sh: SU_CONTRIB_WORK ($WORK) must lie outside the repository ($REPO)" >&2; exit 2 ;;
  esac
  mkdir -p "$WORK"
  # One run at a time per cache directory (two runs would fight over the same build tree).
  exec 9>"$WORK/.lock"
  flock 9

  T0=$(date +%s)
  step() { printf '\n=== [%4ds] %s\n' "$(( $(date +%s) - T0 ))" "$*"; }

  # ---- 1. packages ----------------------------------------------------------------------------------------
  PACKAGES=(build-essential cmake ninja-build dpkg-dev xz-utils python3-dev python3-numpy libeigen3-dev
            zlib1g-dev libboost-math-dev)
  step "1. packages"
  missing=()
  for p in "${PACKAGES[@]}"; do
    if [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)" != installed ]; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
  else
    echo "all installed: ${PACKAGES[*]}"
  fi

  # ---- 2. OpenCV's source, from Debian, without touching the system's apt configuration -------------------
  # The mirror is the one the machine already uses for $SUITE (deb822 .sources or one-line .list format).
  find_mirror() {
    local f
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] || continue
      # Stanzas are separated by blank lines; take the first URI of an enabled "deb" stanza listing $SUITE.
      awk -v suite="$SUITE" '
        function flush() {
          if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " suite " ") && enabled != "no" && uri != "")
            { print uri; found = 1; exit }
          types = ""; suites = ""; uri = ""; enabled = ""
        }
        /^[ \t]*#/ { next }
        /^[ \t]*$/ { flush(); next }
        tolower($1) == "types:"   { $1 = ""; types = $0 }
        tolower($1) == "suites:"  { $1 = ""; suites = $0 }
        tolower($1) == "uris:"    { uri = $2 }
        tolower($1) == "enabled:" { enabled = tolower($2) }
        END { if (!found) flush() }' "$f"
    done
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      # deb [options] URI suite components...
      sed -E -e 's/#.*//' -e 's/\[[^]]*\]//' "$f" | awk -v suite="$SUITE" '$1 == "deb" && $3 == suite { print $2 }'
    done
  }

  SRC="$WORK/src"
  OCV_SRC=$(ls -d "$SRC"/opencv-4.6.0* 2>/dev/null | head -n1 || true)
  step "2. OpenCV source"
  if [ -n "$OCV_SRC" ] && [ -f "$SRC/.extracted" ]; then
    echo "cached: $OCV_SRC"
  else
    MIRROR=$(find_mirror | head -n1)
    MIRROR=${MIRROR:-http://deb.debian.org/debian}
    MIRROR=${MIRROR%/}
    echo "mirror: $MIRROR ($SUITE, deb-src)"
    APTDIR="$WORK/apt"
    rm -rf "$APTDIR" "$SRC"
    mkdir -p "$APTDIR/lists/partial" "$APTDIR/cache/archives/partial" "$APTDIR/sources.list.d" "$SRC"
    echo "deb-src $MIRROR $SUITE main" > "$APTDIR/sources.list"
    # Private source list, list directory and cache: the system's apt state is neither read nor written.
    # Downloads run as root (no _apt sandbox) because these directories are root's.
    APT_OPTS=(-o "Dir::Etc::SourceList=$APTDIR/sources.list" -o "Dir::Etc::SourceParts=$APTDIR/sources.list.d"
              -o "Dir::State::Lists=$APTDIR/lists" -o "Dir::Cache=$APTDIR/cache"
              -o "APT::Sandbox::User=root")
    apt-get "${APT_OPTS[@]}" update
    (cd "$SRC" && apt-get "${APT_OPTS[@]}" source --download-only "opencv/$SUITE")
    DSC=$(ls "$SRC"/opencv_4.6.0*.dsc 2>/dev/null | head -n1 || true)
    if [ -z "$DSC" ]; then
      echo "contrib_build.sh: expected opencv_4.6.0*.dsc from $SUITE, got: $(ls "$SRC")" >&2; exit 1
    fi
    (cd "$SRC" && dpkg-source -x "$(basename "$DSC")")
    OCV_SRC=$(ls -d "$SRC"/opencv-4.6.0* | head -n1)
    # The tarballs are no longer needed once extracted.
    rm -f "$SRC"/*.tar.* "$SRC"/*.dsc
    touch "$SRC/.extracted"
    echo "extracted: $OCV_SRC"
  fi

  # ---- 3. configure and build OpenCV with this module ----------------------------------------------------
  BUILD="$WORK/build"
  step "3. configure OpenCV ($OCV_SRC -> $BUILD) with OPENCV_EXTRA_MODULES_PATH=$REPO/modules"
  # Debian's +dfsg source has no 3rdparty/ tree: everything that would come from there is off, and so are the
  # image/video I/O and GUI back ends, which the checked modules do not need.
  CMAKE_ARGS=(
    -G Ninja -DCMAKE_BUILD_TYPE=Release
    -DOPENCV_EXTRA_MODULES_PATH="$REPO/modules"
    -DBUILD_LIST=core,calib3d,ts,python3,stereo_uncertainty
    -DBUILD_TESTS=ON -DBUILD_PERF_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_DOCS=OFF -DBUILD_opencv_apps=OFF
    -DBUILD_opencv_python3=ON -DBUILD_opencv_python2=OFF -DBUILD_JAVA=OFF -DBUILD_opencv_js=OFF
    -DPYTHON3_EXECUTABLE="$PYTHON" -DPYTHON_DEFAULT_EXECUTABLE="$PYTHON"
    -DWITH_EIGEN=ON
    -DWITH_IPP=OFF -DWITH_ITT=OFF -DWITH_OPENCL=OFF -DWITH_ADE=OFF -DWITH_PROTOBUF=OFF -DWITH_LAPACK=OFF
    -DWITH_QUIRC=OFF -DWITH_CAROTENE=OFF -DWITH_OPENVX=OFF -DWITH_VA=OFF -DWITH_VA_INTEL=OFF -DWITH_CUDA=OFF
    -DWITH_TBB=OFF -DWITH_OPENMP=OFF -DWITH_PTHREADS_PF=ON -DWITH_HALIDE=OFF -DWITH_VULKAN=OFF
    -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_TIFF=OFF -DWITH_WEBP=OFF -DWITH_OPENEXR=OFF -DWITH_JASPER=OFF
    -DWITH_OPENJPEG=OFF -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF -DWITH_IMGCODEC_PXM=OFF
    -DWITH_IMGCODEC_PFM=OFF -DWITH_GDAL=OFF -DWITH_GDCM=OFF
    -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF -DWITH_1394=OFF -DWITH_GPHOTO2=OFF -DWITH_AVFOUNDATION=OFF
    -DWITH_GTK=OFF -DWITH_QT=OFF -DWITH_OPENGL=OFF -DWITH_VTK=OFF -DWITH_WAYLAND=OFF
    -DBUILD_ZLIB=OFF -DBUILD_JPEG=OFF -DBUILD_PNG=OFF -DBUILD_TIFF=OFF -DBUILD_WEBP=OFF -DBUILD_OPENEXR=OFF
    -DBUILD_JASPER=OFF -DBUILD_OPENJPEG=OFF -DBUILD_PROTOBUF=OFF -DBUILD_ITT=OFF -DBUILD_IPP_IW=OFF
    -DOPENCV_GENERATE_PKGCONFIG=OFF -DOPENCV_ENABLE_NONFREE=OFF
    # The build information compiled into core would otherwise hold this clone's path and git describe, so
    # every commit (or another clone) would recompile core and relink every library.
    -DBUILD_INFO_SKIP_EXTRA_MODULES=ON
  )
  # A cache configured from another clone follows this one: OpenCV re-registers each module's location on
  # every configure (CACHE INTERNAL), so only our module's objects are rebuilt.
  cmake -S "$OCV_SRC" -B "$BUILD" "${CMAKE_ARGS[@]}" > "$WORK/configure.log" 2>&1 || {
    tail -n 60 "$WORK/configure.log"; echo "contrib_build.sh: OpenCV configure failed, see $WORK/configure.log" >&2; exit 1; }
  grep -E "^-- +(OpenCV modules:|To be built:|Disabled by dependency:|Unavailable:|C\+\+ standard:|Eigen:|Python 3:|Interpreter:|numpy:)" \
    "$WORK/configure.log" || true
  if ! grep -q "To be built:.*stereo_uncertainty" "$WORK/configure.log"; then
    echo "contrib_build.sh: stereo_uncertainty is not among the modules to be built, see $WORK/configure.log" >&2; exit 1
  fi

  # OpenCV's rule for the Python binding generator depends on the headers' mtimes, not on their list
  # (headers.txt): a header added with an older mtime (another clone, a checkout) would leave stale
  # bindings, and cv2.cpp would not see it. Regenerate whenever the list changed.
  GEN="$BUILD/modules/python_bindings_generator"
  if [ -f "$GEN/headers.txt" ] && ! cmp -s "$GEN/headers.txt" "$WORK/python_headers.last"; then
    rm -f "$GEN"/pyopencv_generated_*.h "$GEN/pyopencv_signatures.json"
    cp "$GEN/headers.txt" "$WORK/python_headers.last"
  fi

  step "3b. build OpenCV's modules (-j$JOBS)"
  cmake --build "$BUILD" -j "$JOBS" --target opencv_core opencv_calib3d opencv_ts
  if [ "$PREPARE_ONLY" = 1 ]; then
    step "prepared: OpenCV's modules are built in $BUILD"
    return 0
  fi

  # ---- 4. the module, its C++ tests against opencv_ts ------------------------------------------------------
  step "4. build opencv_stereo_uncertainty, its tests and the Python bindings (-j$JOBS)"
  cmake --build "$BUILD" -j "$JOBS" --target opencv_stereo_uncertainty opencv_test_stereo_uncertainty opencv_python3

  FAIL=0
  step "4b. run opencv_test_stereo_uncertainty"
  GTEST_JSON="$WORK/gtest_stereo_uncertainty.json"
  rm -f "$GTEST_JSON"
  if (cd "$REPO" && SU_DATA_DIR="$REPO/samples/data" OPENCV_TEST_DATA_PATH="$REPO/samples/data" \
        "$BUILD/bin/opencv_test_stereo_uncertainty" --gtest_color=no --gtest_output="json:$GTEST_JSON"); then
    echo "C++ tests: passed"
  else
    echo "C++ tests: FAILED" >&2; FAIL=1
  fi

  # ---- 5. Python -------------------------------------------------------------------------------------------
  # OpenCV 4.6 lays out an importable cv2 package (a loader that finds the built extension) in
  # <build>/python_loader; the bare extension lives in <build>/lib/python3.
  if [ -f "$BUILD/python_loader/cv2/__init__.py" ]; then
    PYPATH="$BUILD/python_loader"
  else
    PYPATH="$BUILD/lib/python3"
  fi
  step "5. Python test (PYTHONPATH=$PYPATH)"
  PY_LOG="$WORK/python_test.log"
  rm -f "$PY_LOG"
  if (cd "$REPO" && PYTHONPATH="$PYPATH" SU_EXPECT_CV2_UNDER="$BUILD" \
        "$PYTHON" modules/stereo_uncertainty/misc/python/test/test_stereo_uncertainty.py -v 2>&1 | tee "$PY_LOG"); then
    echo "Python tests: passed"
  else
    echo "Python tests: FAILED" >&2; FAIL=1
  fi

  # One closing line over both suites, from GoogleTest's JSON report (disabled tests are not counted) and
  # unittest's "Ran N tests" / "OK (skipped=k)" / "FAILED (failures=f, errors=e, ...)".
  step "done"
  "$PYTHON" - "$GTEST_JSON" "$PY_LOG" <<'PY'
import json, os, re, sys
passed = failed = skipped = 0
if os.path.exists(sys.argv[1]):
    for suite in json.load(open(sys.argv[1]))["testsuites"]:
        for test in suite["testsuite"]:
            if test.get("status") != "RUN":
                continue
            if test.get("failures"):
                failed += 1
            elif test.get("result") == "SKIPPED":
                skipped += 1
            else:
                passed += 1
else:
    failed += 1  # the test program crashed before writing its report
log = open(sys.argv[2]).read() if os.path.exists(sys.argv[2]) else ""
ran = re.search(r"^Ran (\d+) tests? in ", log, re.M)
outcome = re.search(r"^(OK|FAILED)(?: \((.*)\))?$", log, re.M)
if ran and outcome:
    counts = {k: int(v) for k, v in re.findall(r"(\w+)=(\d+)", outcome.group(2) or "")}
    py_failed = counts.get("failures", 0) + counts.get("errors", 0) + counts.get("unexpected_successes", 0)
    py_skipped = counts.get("skipped", 0) + counts.get("expected_failures", 0)
    failed += py_failed
    skipped += py_skipped
    passed += int(ran.group(1)) - py_failed - py_skipped
else:
    failed += 1  # unittest did not report (cv2 or the test module failed to import)
print("contrib: %d passed, %d failed, %d skipped" % (passed, failed, skipped))
PY
  return "$FAIL"
}

main "$@"
