# sweep: one row per grid cell, for points and for segments, on both built-in systems; bad grids are errors.
source "$(dirname "$0")/lib_e2e.sh"

"$TOOL" sweep --z 1000:3000:1000 --x-frac 0,0.8 --sigma-p 0.5,1 --method all --samples 2000 --output "$WORK/points.csv"
python3 - "$WORK/points.csv" <<'PY' && pass "points grid: 12 rows, ok, methods agree" || fail "points grid"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 3 * 2 * 2, len(rows)
for r in rows:
    assert r["status"] == "ok", r["status"]
    # 2000 samples: MC sigma s.e. 1.6%; linearization within 1% + 5 s.e.
    assert abs(float(r["linear_sigma_z"]) / float(r["montecarlo_sigma_z"]) - 1) < 0.09, r
PY
"$TOOL" sweep --grid segments --calib paper-endoscope --z=10,25 --orientation x,z --length 1 --sigma-p 0.3 \
  --method linear,unscented,interval-unscented --output "$WORK/segments.csv"
python3 - "$WORK/segments.csv" <<'PY' && pass "segment grid: 4 rows, interval contains the UT mean" || fail "segment grid"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, len(rows)
for r in rows:
    assert r["status"] == "ok", r["status"]
    assert float(r["interval_unscented_lower"]) <= float(r["unscented_mean"]) <= float(r["interval_unscented_upper"]), r
PY
# Point sampling's Gaussian-points check in the segment grid: columns point_sampling_point_skewness and
# point_sampling_non_gaussian_points; sigma_p = 1 px at 40 mm is below the limit, 2 px above it (flagged, still ok
# with numbers), and one warning line on stderr counts the flagged rows.
"$TOOL" sweep --grid segments --calib paper-endoscope --z 40 --orientation x,z --length 1 --sigma-p 1,2 \
  --method point-sampling --point-samples 2000 --output "$WORK/check.csv" 2>"$WORK/check.err"
python3 - "$WORK/check.csv" <<'PY' && pass "segment grid: non-Gaussian points flagged only at sigma_p = 2 px" || fail "segment grid check: $(cat "$WORK/check.err")"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, len(rows)
for r in rows:
    assert r["status"] == "ok", r["status"]
    flagged = float(r["sigma_p"]) > 1.5
    assert int(float(r["point_sampling_non_gaussian_points"])) == int(flagged), r
    assert (float(r["point_sampling_point_skewness"]) > 0.4) == flagged, r
    assert float(r["point_sampling_sigma"]) > 0, r
PY
[ "$(wc -l <"$WORK/check.err")" = 1 ] && grep -q "^stereo_uncertainty sweep: warning: point-sampling: 2 rows have non-Gaussian points (largest point_skewness 0.6[0-9] > --max-point-skewness 0.4)" "$WORK/check.err" \
  && pass "sweep: one warning line for the flagged rows" || fail "sweep warning: $(cat "$WORK/check.err")"
# OpenCV's stereo_calib rig (CALIB_RATIONAL_MODEL, lengths in squares): beyond the fold radius of its
# distortion (x/z > 1.165 in view 0) every cell has its own status, and the field of x-frac stops before it.
SC="$DATA/stereo_calib_intrinsics.yml,$DATA/stereo_calib_extrinsics.yml"
"$TOOL" sweep --calib "$SC" --z 15 --x 18,27,50 --method linear,unscented --output "$WORK/fold.csv"
"$TOOL" sweep --calib "$SC" --z 10,15,30 --x-frac -0.99,0,0.99 --method linear --output "$WORK/field.csv"
python3 - "$WORK/fold.csv" "$WORK/field.csv" <<'PY' && pass "stereo_calib: folded cells are distortion_fold, the field is inside the fold radius" || fail "stereo_calib fold"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["distortion_fold"] * 3, [r["status"] for r in rows]
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 9 and all(r["status"] == "ok" for r in rows), [r["status"] for r in rows]
assert all(abs(float(r["x"])) / float(r["z"]) < 1.165 for r in rows), rows
PY
expect_error "unknown grid" "--grid" "$TOOL" sweep --grid cubes --z 1000 --output "$WORK/out.csv"
expect_error "bad range" "--z" "$TOOL" sweep --z 3000:1000:100 --output "$WORK/out.csv"
expect_error "segment method on points" "--method" "$TOOL" sweep --z 1000 --method ellipsoid --output "$WORK/out.csv"
finish
