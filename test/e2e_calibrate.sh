# corners and calibrate on OpenCV's own stereo images (Debian's opencv-doc, installed by run.sh): the CSV
# contract, the calibration file used unchanged by point and measure, the report, and the bad-input errors.
source "$(dirname "$0")/lib_e2e.sh"

IMG=/usr/share/doc/opencv-doc/examples/data
LIST="$IMG/stereo_calib.xml"
if [ ! -f "$LIST" ] || [ ! -f "$IMG/left01.jpg" ]; then
  fail "opencv-doc's stereo images are missing ($LIST): apt-get install opencv-doc (run.sh does)"
  finish
  exit 1
fi

# ---- corners ---------------------------------------------------------------------------------------------
"$TOOL" corners --images "$LIST" --board 9x6 --output "$WORK/corners.csv" >"$WORK/corners.out" 2>"$WORK/corners.err"
python3 - "$WORK/corners.csv" <<'PY' && pass "corners: 13 pairs x 54 corners, columns pair,corner,u1,v1,u2,v2" || fail "corners CSV"
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
assert rows[0] == ["pair", "corner", "u1", "v1", "u2", "v2"], rows[0]
body = [[float(x) for x in r] for r in rows[1:]]
assert len(body) == 13 * 54, len(body)
for i, r in enumerate(body):
    assert r[0] == i // 54 and r[1] == i % 54, r
    assert 0 < r[2] < 640 and 0 < r[4] < 640 and 0 < r[3] < 480 and 0 < r[5] < 480, r
# The same physical corner in both images: corner 0 and corner 53 lie on the same side in both (the right image
# is shifted by the disparity, not mirrored).
for p in range(13):
    a, b = body[54 * p], body[54 * p + 53]
    assert (b[2] - a[2]) * (b[4] - a[4]) + (b[3] - a[3]) * (b[5] - a[5]) > 0, p
PY
[ ! -s "$WORK/corners.err" ] && pass "corners: nothing on stderr when every pair is found" || fail "corners stderr: $(cat "$WORK/corners.err")"

# A list with one pair whose right image has no board: the pair is left out and reported on stderr.
mkdir -p "$WORK/imgs"
cp "$IMG"/left0[1-4].jpg "$IMG"/right0[1-4].jpg "$WORK/imgs/"
# A blank image (a valid 8-bit PGM) in place of right04.
python3 - "$WORK/imgs/blank.pgm" <<'PY'
import sys
open(sys.argv[1], "wb").write(b"P5\n640 480\n255\n" + bytes([128]) * (640 * 480))
PY
write_list() {  # write_list FILE NAME...
  local f="$1"; shift
  { echo '<?xml version="1.0"?>'; echo '<opencv_storage>'; echo '<imagelist>'
    for n in "$@"; do echo "\"$n\""; done; echo '</imagelist>'; echo '</opencv_storage>'; } >"$f"
}
write_list "$WORK/imgs/four.xml" left01.jpg right01.jpg left02.jpg right02.jpg left03.jpg right03.jpg left04.jpg blank.pgm
"$TOOL" corners --images="$WORK/imgs/four.xml" --board=9x6 --output="$WORK/four.csv" >/dev/null 2>"$WORK/four.err"
if [ "$(wc -l <"$WORK/four.err")" -eq 1 ] && grep -q "pair 3: .*blank.pgm; pair left out" "$WORK/four.err" &&
   [ "$(cut -d, -f1 "$WORK/four.csv" | sort -u | tr '\n' ' ')" = "0 1 2 pair " ]; then
  pass "corners: a pair without a board is left out and reported: $(cat "$WORK/four.err")"
else fail "corners with a blank image: $(cat "$WORK/four.err"); pairs $(cut -d, -f1 "$WORK/four.csv" | sort -u | tr '\n' ' ')"; fi

# ---- bad input: one line naming the file, exit status 2, no output file --------------------------------------
write_list "$WORK/imgs/missing.xml" left01.jpg right01.jpg left02.jpg nothere.jpg
printf 'not an image list\n' >"$WORK/imgs/garbage.xml"
write_list "$WORK/imgs/odd.xml" left01.jpg right01.jpg left02.jpg
write_list "$WORK/imgs/two.xml" left01.jpg right01.jpg left02.jpg right02.jpg left04.jpg blank.pgm
write_list "$WORK/imgs/blank.xml" blank.pgm blank.pgm
for cmd in corners calibrate; do
  extra=(); [ "$cmd" = calibrate ] && extra=(--square 1)
  ext=csv; [ "$cmd" = calibrate ] && ext=yml
  expect_error "$cmd: missing image" "nothere.jpg" "$TOOL" $cmd --images "$WORK/imgs/missing.xml" --board 9x6 "${extra[@]}" --output "$WORK/out.$ext"
  expect_error "$cmd: unreadable list" "garbage.xml" "$TOOL" $cmd --images "$WORK/imgs/garbage.xml" --board 9x6 "${extra[@]}" --output "$WORK/out.$ext"
  expect_error "$cmd: missing list" "nolist.xml" "$TOOL" $cmd --images "$WORK/imgs/nolist.xml" --board 9x6 "${extra[@]}" --output "$WORK/out.$ext"
  expect_error "$cmd: odd list" "odd.xml.*alternating" "$TOOL" $cmd --images "$WORK/imgs/odd.xml" --board 9x6 "${extra[@]}" --output "$WORK/out.$ext"
  expect_error "$cmd: no corners found" "blank.xml: no 9x6 chessboard" "$TOOL" $cmd --images "$WORK/imgs/blank.xml" --board 9x6 "${extra[@]}" --output "$WORK/out.$ext"
  expect_error "$cmd: wrong board size" "left0[0-9].jpg: the image shows a board of 9x6 inner corners or more, larger than --board 8x6" "$TOOL" $cmd --images "$WORK/imgs/four.xml" --board 8x6 "${extra[@]}" --output "$WORK/out.$ext"
  expect_error "$cmd: malformed board" "--board: '9by6'" "$TOOL" $cmd --images "$WORK/imgs/four.xml" --board 9by6 "${extra[@]}" --output "$WORK/out.$ext"
done
expect_error "calibrate: fewer than 3 pairs" "two.xml: 2 pairs .* at least 3" "$TOOL" calibrate --images "$WORK/imgs/two.xml" --board 9x6 --square 1 --output "$WORK/out.yml"
expect_error "calibrate: fewer than 3 pairs after --exclude" "corners.csv: 2 pairs" "$TOOL" calibrate --corners "$WORK/corners.csv" --image-size 640x480 --board 9x6 --square 1 --exclude 0,1,2,3,4,5,6,7,8,9,10 --output "$WORK/out.yml"
expect_error "calibrate: bad --square" "--square" "$TOOL" calibrate --images "$LIST" --board 9x6 --square -1 --output "$WORK/out.yml"
expect_error "calibrate: bad --covariance" "--covariance: 'exact'" "$TOOL" calibrate --images "$LIST" --board 9x6 --square 1 --covariance exact --output "$WORK/out.yml"
expect_error "calibrate: corners of another board" "corners.csv.*8x6" "$TOOL" calibrate --corners "$WORK/corners.csv" --image-size 640x480 --board 8x6 --square 1 --output "$WORK/out.yml"
expect_error "calibrate: --corners without --image-size" "--image-size" "$TOOL" calibrate --corners "$WORK/corners.csv" --board 9x6 --square 1 --output "$WORK/out.yml"

# ---- calibrate: the file, the report, and the file used unchanged by point and measure -----------------------
"$TOOL" calibrate --images "$LIST" --board 9x6 --square 1 --output "$WORK/rig.yml" --report "$WORK/report.json" \
  >"$WORK/calib.out"
cat "$WORK/calib.out"
python3 - "$WORK/rig.yml" "$WORK/report.json" <<'PY' && pass "calibrate: full Sigma_k, sigma_p, report" || fail "calibrate outputs"
import json, re, sys
rig = open(sys.argv[1]).read()
assert "calibration_covariance:" in rig and "image_point_sigma:" in rig, "nodes missing"
r = json.load(open(sys.argv[2]))
n = len(r["param_names"])
assert n == 2 * (5 + 5 + 6), n  # per view: fx fy cx cy skew, k1 k2 p1 p2 k3, rx ry rz tx ty tz
assert r["pairs_used"] == 13 and r["covariance"] == "jackknife"
# Stated in the issue for OpenCV's 13 pairs with the spacing-sized window: RMS ~0.2 px, sigma_p ~0.10 px,
# left-right correlation ~0.5, jackknife / analytic 1.8-2.5 (median), pair 7 (left08/right08) suspect.
assert 0.15 < r["rms"] < 0.25, r["rms"]
assert 0.08 < r["image_point_sigma"] < 0.13, r["image_point_sigma"]
assert r["image_point_sigma"] < 0.85 * r["rms_over_sqrt2"], (r["image_point_sigma"], r["rms_over_sqrt2"])
assert 0.3 < r["left_right_correlation"] < 0.7, r["left_right_correlation"]
assert 1.5 < r["jackknife_over_analytic"]["median"] < 3.0, r["jackknife_over_analytic"]
assert r["suspect_pairs"] == [7], r["suspect_pairs"]
assert len(r["per_pair"]) == 13 and r["per_pair"][7]["suspect"] == 1
for k in ("rms_left", "rms_right", "pose_fit_rms", "outliers", "left", "right"):
    assert k in r["per_pair"][0], k
assert len(r["sigma_analytic"]) == n and len(r["sigma_jackknife"]) == n
PY
"$TOOL" point --calib "$WORK/rig.yml" --calib-cov --point 1,1,12 --method linear --output "$WORK/point.json" >/dev/null
"$TOOL" point --calib "$WORK/rig.yml" --point 1,1,12 --method linear --output "$WORK/point_image.json" >/dev/null
python3 - "$WORK/point.json" "$WORK/point_image.json" <<'PY' && pass "point --calib RIG.yml --calib-cov: sigma_p from the file, calibration error added" || fail "point with the calibrated rig"
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert a["calibration_error"] == 1 and b["calibration_error"] == 0
assert 0.08 < a["sigma_p"][0] < 0.13 and a["sigma_p"] == b["sigma_p"], a["sigma_p"]
ta, tb = (sum(d["methods"]["linear"]["cov"][i] for i in (0, 4, 8)) for d in (a, b))
assert ta > 1.05 * tb, (ta, tb)
PY
"$TOOL" measure --calib "$WORK/rig.yml" --calib-cov --kind length --points "0,0,12;1,0,12" --method linear,unscented --output "$WORK/measure.json" >/dev/null \
  && pass "measure --calib RIG.yml --calib-cov" || fail "measure with the calibrated rig"
"$TOOL" calibrate --corners "$WORK/corners.csv" --image-size 640x480 --board 9x6 --square 1 --exclude 7 \
  --covariance analytic --output "$WORK/rig_analytic.json" >/dev/null
grep -q '"calibration_covariance"' "$WORK/rig_analytic.json" && pass "calibrate --corners --exclude --covariance analytic (JSON)" \
  || fail "calibrate --corners: $(head -c 300 "$WORK/rig_analytic.json")"

finish
