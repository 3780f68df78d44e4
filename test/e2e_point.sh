# point: every method on both built-in systems; the JSON holds what the contract says, the methods agree, and a
# point no view sees is a one-line error.
source "$(dirname "$0")/lib_e2e.sh"

check_json() {  # FILE: linear, unscented and montecarlo agree on sigma within 3% (2e4 MC samples: s.e. 0.5%)
  python3 - "$1" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
m = j["methods"]
for k in ("linear", "unscented", "montecarlo"):
    for f, n in (("mean", 3), ("bias", 3), ("cov", 9), ("sigma", 3)):
        assert len(m[k][f]) == n, (k, f)
mc = m["montecarlo"]
assert mc["samples"] == 20000 and mc["failed"] == 0, mc
assert len(mc["stderr_sigma"]) == 3 and len(mc["z_interval"]) == 2
assert mc["z_interval"][0] < j["point"][2] < mc["z_interval"][1]
for k in ("linear", "unscented"):
    for a in range(3):
        rel = abs(m[k]["sigma"][a] / mc["sigma"][a] - 1)
        assert rel < 0.03, (k, a, rel)
print("sigma_z:", [m[k]["sigma"][2] for k in ("linear", "unscented", "montecarlo")])
PY
}

"$TOOL" point --point 0,0,2000 --sigma-p 1 --samples 20000 --output "$WORK/rig.json" >"$WORK/rig.txt"
# The table prints significant digits: a linearization bias of ~1e-14 is not "0.00000".
grep -q "^linear " "$WORK/rig.txt" && ! grep -qE " -?0\.00000( |$)" "$WORK/rig.txt" && grep -q "^point (0, 0, 2000) mm on paper-rig" "$WORK/rig.txt" \
  && pass "point table: significant digits, mm for a built-in system" || fail "point table: $(cat "$WORK/rig.txt")"
check_json "$WORK/rig.json" && pass "paper-rig point" || fail "paper-rig point"
# Monte Carlo's failed samples are in the table as in the JSON: near the pole of stereo_calib's first view
# (r / r* ~ 0.998) a sigma_p of 3 px sends ~2% of the samples beyond the fold.
"$TOOL" point --calib "$DATA/stereo_calib_intrinsics.yml,$DATA/stereo_calib_extrinsics.yml" --point 17.46,0,15 \
  --sigma-p 3 --samples 20000 --method montecarlo --output "$WORK/pole.json" >"$WORK/pole.txt" 2>/dev/null
failed=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["methods"]["montecarlo"]["failed"])' "$WORK/pole.json")
[ "$failed" -gt 0 ] && grep -qx "montecarlo: 20000 samples, $failed failed" "$WORK/pole.txt" \
  && pass "point table: Monte Carlo's $failed failed samples of 20000" || fail "point table, failed samples: $(cat "$WORK/pole.txt")"
"$TOOL" point --calib paper-endoscope --point=-2,1,25 --sigma-p=0.3 --samples=20000 --output "$WORK/endo.json" >/dev/null
check_json "$WORK/endo.json" && pass "paper-endoscope point" || fail "paper-endoscope point"
"$TOOL" point --calib "$DATA/paper_rig.yml" --calib-cov --point 100,0,1500 --samples 20000 --method linear,montecarlo --output "$WORK/calib.yml" >/dev/null
grep -q "calibration_error: 1" "$WORK/calib.yml" && pass "calibration error from the file" || fail "calibration error flag"

expect_error "point behind the cameras" "not seen by view 1 \(behind_view\)" "$TOOL" point --point 0,0,-100 --output "$WORK/out.json"
# stereo_calib writes no image size: a warning says outside_image cannot be reported, then the one-line error.
rc=0; "$TOOL" point --calib "$DATA/stereo_calib_intrinsics.yml,$DATA/stereo_calib_extrinsics.yml" --point 50,0,15 \
  --output "$WORK/out.json" 2>"$WORK/fold.err" || rc=$?
[ "$rc" -eq 2 ] && [ "$(wc -l <"$WORK/fold.err")" -eq 2 ] && grep -q "warning: .* gives no image size for view 1" "$WORK/fold.err" \
  && tail -1 "$WORK/fold.err" | grep -q "not seen by view 1 (distortion_fold)" && [ ! -e "$WORK/out.json" ] \
  && pass "point beyond the distortion's fold (stereo_calib): $(tail -1 "$WORK/fold.err")" \
  || fail "point beyond the fold: rc $rc, $(cat "$WORK/fold.err")"
expect_error "point outside the images" "outside_image" "$TOOL" point --point 5000,0,1000 --output "$WORK/out.json"
expect_error "bad method" "--method" "$TOOL" point --point 0,0,2000 --method bogus --output "$WORK/out.json"
expect_error "bad probability" "--probability" "$TOOL" point --point 0,0,2000 --probability 1.5 --output "$WORK/out.json"
expect_error "non-positive samples" "--samples" "$TOOL" point --point 0,0,2000 --samples 0 --output "$WORK/out.json"
expect_error "calib-cov without one" "no covariance" "$TOOL" point --point 0,0,2000 --calib-cov --output "$WORK/out.json"
expect_error "csv output refused" "point writes .json, .yml \(.yaml\) or .xml, not .csv" "$TOOL" point --point 0,0,2000 --output "$WORK/out.csv"
finish
