# The installed CMake package works for a user's own project: install the standalone build to a scratch
# prefix, configure test/consumer with find_package(opencv_stereo_uncertainty), build and run it.
source "$(dirname "$0")/lib_e2e.sh"
BUILD="$(cd "$(dirname "$TOOL")/.." && pwd)"
cmake --install "$BUILD" --prefix "$WORK/prefix" >"$WORK/install.log" 2>&1 && pass "install" || fail "install: $(tail -3 "$WORK/install.log")"
cmake -S "$ROOT/test/consumer" -B "$WORK/consumer" -DCMAKE_PREFIX_PATH="$WORK/prefix" >"$WORK/configure.log" 2>&1 \
  && pass "find_package(opencv_stereo_uncertainty)" || fail "configure: $(tail -5 "$WORK/configure.log")"
cmake --build "$WORK/consumer" >"$WORK/build.log" 2>&1 && pass "build the consumer" || fail "build: $(tail -5 "$WORK/build.log")"
out=$(LD_LIBRARY_PATH="$WORK/prefix/lib" "$WORK/consumer/consumer") && pass "run: $out" || fail "run: $out"

# The installed tool runs from its prefix, with no LD_LIBRARY_PATH (its install RPATH is bin/../lib), on an
# installed copy of the prefix moved elsewhere too.
out=$(env -u LD_LIBRARY_PATH "$WORK/prefix/bin/stereo_uncertainty" point --calib paper-rig --point 0,0,2000 \
  --samples 2000 --output "$WORK/installed.json" 2>&1) \
  && echo "$out" | grep -q "^linear " && pass "installed tool runs from its prefix" || fail "installed tool: $out"
rm -rf "$WORK/moved" && cp -a "$WORK/prefix" "$WORK/moved"
out=$(env -u LD_LIBRARY_PATH "$WORK/moved/bin/stereo_uncertainty" --help 2>&1) \
  && pass "installed tool runs from a moved prefix" || fail "moved prefix: $out"

# The README's C++ sample on the shipped stereo_calib files.
"$BUILD/bin/stereo_calib_uncertainty" --intrinsics="$DATA/paper_rig_intrinsics.yml" --extrinsics="$DATA/paper_rig_extrinsics.yml" \
  --sigma-p=1 >"$WORK/sample.txt" 2>&1
rows=$(grep -cE '^ +[0-9]+ +[0-9.]+ +[0-9.]+ +[0-9.]+$' "$WORK/sample.txt" || true)
[ "$rows" -eq 4 ] && pass "stereo_calib_uncertainty prints 4 depths" || fail "stereo_calib_uncertainty: $(cat "$WORK/sample.txt")"
finish
