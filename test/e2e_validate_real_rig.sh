# samples/validate_real_rig on OpenCV's 13 stereo pairs (Debian's opencv-doc): the held-out predictions of this
# module (sigma_p and the full Sigma_k of calibrateStereoRig) hold on real images, and the same with OpenCV's
# diagonal per-camera standard deviations in place of Sigma_k fails (the negative control). One run.
source "$(dirname "$0")/lib_e2e.sh"

IMG=/usr/share/doc/opencv-doc/examples/data
VALIDATE="$(dirname "$TOOL")/validate_real_rig"
if [ ! -f "$IMG/stereo_calib.xml" ]; then
  fail "opencv-doc's stereo images are missing ($IMG): apt-get install opencv-doc (run.sh does)"
  finish
  exit 1
fi
"$TOOL" corners --images "$IMG/stereo_calib.xml" --board 9x6 --output "$WORK/corners.csv" >/dev/null
"$VALIDATE" --corners "$WORK/corners.csv" --image-size=640x480 --board 9x6 --square 1 --output "$WORK/val" | tee "$WORK/val.out"

# The acceptance figures of issue #9: pooled z robust std (1.4826 MAD) in [0.8, 1.25], >= 90% of |z| < 2,
# pooled within-pair spread ratio in [0.8, 1.25]; the control must miss at least one of them.
python3 - "$WORK/val/summary.json" "$WORK/val/lengths.csv" "$WORK/val/pairs.csv" <<'PY' && pass "held-out prediction holds; OpenCV's diagonal std devs fail" || fail "validation figures"
import csv, json, sys
s = json.load(open(sys.argv[1]))
assert s["pairs"] == 13 and s["suspect_pairs"] == [7], (s["pairs"], s["suspect_pairs"])
assert s["held_out_pairs"] == 12 and s["lengths"] == 12 * 93, s["lengths"]
k, c = s["sigma_k"], s["control_opencv_diagonal"]
ok = lambda f: 0.8 <= f["z_robust_sigma"] <= 1.25 and f["fraction_abs_z_below_2"] >= 0.9 and 0.8 <= f["spread_ratio"] <= 1.25
assert ok(k) and k["pass"] == 1, k
assert not ok(c) and c["pass"] == 0, c
# The files behind the figures agree with them.
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 12 * 93
frac = sum(abs(float(r["z"])) < 2 for r in rows) / len(rows)
assert abs(frac - k["fraction_abs_z_below_2"]) < 1e-12, (frac, k)
assert len(list(csv.DictReader(open(sys.argv[3])))) == 12
PY
expect_error "validate_real_rig: missing corners file" "nothere.csv" "$VALIDATE" --corners "$WORK/nothere.csv" --output "$WORK/out.d"
expect_error "validate_real_rig: unknown option" "unknown option '--bogus'" "$VALIDATE" --corners "$WORK/corners.csv" --output "$WORK/out.d" --bogus 1
finish
