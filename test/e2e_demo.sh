# The main job runs on the built-in rig and prints a row per point with status ok.
source "$(dirname "$0")/lib_e2e.sh"
"$TOOL" demo --trials 200 >"$WORK/demo.txt"
cat "$WORK/demo.txt"
rows=$(grep -cE '^\([-0-9.]+, [-0-9.]+, [-0-9.]+\) +ok ' "$WORK/demo.txt" || true)
[ "$rows" -eq 6 ] && pass "demo prints 6 ok rows" || fail "demo printed $rows ok rows, expected 6"
# On OpenCV's stereo_calib rig (lengths in squares, baseline 3.34) the depths come from the calibration:
# 5, 10 and 15 baselines, every row ok (the fixed 1000-3000 mm depths failed or were absurd there).
"$TOOL" demo --calib "$DATA/stereo_calib_intrinsics.yml,$DATA/stereo_calib_extrinsics.yml" --trials 200 \
  >"$WORK/sc.txt" 2>"$WORK/sc.err"
cat "$WORK/sc.txt"
rows=$(grep -cE '^\([-0-9.]+, [-0-9.]+, (16\.7|33\.4|50\.1)\) +ok ' "$WORK/sc.txt" || true)
# Significant digits, as the point table: a bias of 4e-5 squares is not "0.0000".
[ "$rows" -eq 6 ] && grep -q "the calibration's unit" "$WORK/sc.txt" && ! grep -qE " -?0\.0000( |$)" "$WORK/sc.txt" \
  && pass "stereo_calib demo: 6 ok rows at 5-15 baselines, significant digits" \
  || fail "stereo_calib demo: $rows ok rows (expected 6), or a 0.0000 entry: $(cat "$WORK/sc.txt")"
"$TOOL" demo --z 1500,2500 --trials 50 >"$WORK/z.txt"
rows=$(grep -cE '^\([-0-9.]+, [-0-9.]+, (1500|2500)\.0\) +ok ' "$WORK/z.txt" || true)
[ "$rows" -eq 4 ] && pass "demo --z" || fail "demo --z printed $rows ok rows: $(cat "$WORK/z.txt")"
finish
