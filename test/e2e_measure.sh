# measure: every method on a segment of each built-in system; the JSON holds what the contract says and the
# paper's relations between the methods hold; bad input is a one-line error and leaves no file.
source "$(dirname "$0")/lib_e2e.sh"

# check_json FILE TRUE: the contract's fields, and the relations every run must show: the interval analyses
# contain the Monte Carlo interval and the ellipsoid range, and lin/UT + interval analysis nearly coincide.
check_json() {
  python3 - "$1" "$2" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["kind"] == "length" and j["unit"] == "mm", j["kind"]
assert abs(j["true_value"] - float(sys.argv[2])) < 1e-9, j["true_value"]
m = j["methods"]
assert sorted(m) == sorted(["linear", "unscented", "montecarlo", "point-sampling", "interval-linear",
                           "interval-unscented", "ellipsoid"]), list(m)
for k, v in m.items():
    assert v["status"] == "ok", (k, v["status"])
    assert len(v["interval"]) == 2 and v["interval"][0] < v["interval"][1], (k, v["interval"])
for k in ("linear", "unscented", "montecarlo", "point-sampling"):
    for f in ("mean", "bias", "sigma"):
        assert isinstance(m[k][f], float), (k, f)
    assert abs(m[k]["bias"] - (m[k]["mean"] - j["true_value"])) < 1e-9
mc = m["montecarlo"]
assert mc["samples"] == 20000 and mc["failed"] == 0, mc
for f in ("shortest_interval", "stderr_interval"):
    assert len(mc[f]) == 2, f
h = mc["histogram"]
assert len(h["edges"]) == len(h["counts"]) + 1 and sum(h["counts"]) == 20000
assert mc["shortest_interval"][1] - mc["shortest_interval"][0] <= mc["interval"][1] - mc["interval"][0] + 1e-12
lo, hi = mc["interval"]
se = mc["stderr_interval"]
for k in ("interval-linear", "interval-unscented", "ellipsoid"):
    a, b = m[k]["interval"]
    assert a <= lo + 4 * se[0] and b >= hi - 4 * se[1], (k, m[k]["interval"], mc["interval"])
    assert m[k]["region_dof"] == 6, m[k]
e, il, iu = m["ellipsoid"]["interval"], m["interval-linear"]["interval"], m["interval-unscented"]["interval"]
assert iu[0] <= e[0] + 1e-12 and e[1] <= iu[1] + 1e-12, (e, iu)
w = iu[1] - iu[0]
assert abs(il[0] - iu[0]) < 0.01 * w and abs(il[1] - iu[1]) < 0.01 * w, (il, iu)
# Point sampling: the sample-based fields and its check; its interval within 5% of the MC width of MC's.
ps = m["point-sampling"]
assert ps["samples"] == 4096 and ps["failed"] == 0, ps
for f in ("shortest_interval", "stderr_interval", "skewness", "point_skewness"):
    assert f in ps, f
assert 0 < ps["point_skewness"] < 0.3, ps["point_skewness"]
assert ps["non_gaussian_points"] == 0, ps
assert abs(ps["interval"][0] - lo) <= 0.05 * (hi - lo) and abs(ps["interval"][1] - hi) <= 0.05 * (hi - lo), ps["interval"]
print("MC", mc["interval"], "skewness", round(mc["skewness"], 3), "IA-UT", iu, "ellipsoid", e)
PY
}

# The paper's x-segment (r = 1 mm) on the endoscope at z = 25 mm, with the = form for a leading '-'.
"$TOOL" measure --calib paper-endoscope --kind length "--points=-0.5,0,25;0.5,0,25" --sigma-p 0.3 --samples 20000 \
  --output "$WORK/endo.json" >"$WORK/endo.txt"
check_json "$WORK/endo.json" 1 && pass "paper-endoscope x-segment" || fail "paper-endoscope x-segment: $(cat "$WORK/endo.txt")"
# Skewed: Monte Carlo's mean is above the true length, its interval is not symmetric about the mean.
python3 - "$WORK/endo.json" <<'PY' && pass "x-segment skewed and biased" || fail "x-segment not skewed"
import json, sys
mc = json.load(open(sys.argv[1]))["methods"]["montecarlo"]
assert mc["skewness"] - 4 * mc["stderr_skewness"] > 1, mc["skewness"]
assert mc["bias"] > 4 * mc["stderr_mean"], mc["bias"]
lo, hi = mc["interval"]
assert hi - mc["mean"] > 2 * (mc["mean"] - lo), mc["interval"]
PY

# The same at z = 32.5 mm, where the ellipsoid's upper bound used to be NaN (0/0 in the secular equation's hard
# case), written as ".Nan": the file must be strict JSON (no NaN or Infinity literal either) and pass the checks.
"$TOOL" measure --calib paper-endoscope --kind length "--points=-0.5,0,32.5;0.5,0,32.5" --sigma-p 0.3 --samples 20000 \
  --output "$WORK/endo32.json" >"$WORK/endo32.txt"
python3 -c "
import json, sys
def reject(c): raise ValueError('non-finite literal ' + c)
json.load(open(sys.argv[1]), parse_constant=reject)" "$WORK/endo32.json" \
  && check_json "$WORK/endo32.json" 1 && pass "paper-endoscope x-segment at z = 32.5: strict JSON" \
  || fail "paper-endoscope x-segment at z = 32.5: $(cat "$WORK/endo32.txt")"

# A 100 mm z-segment on the rig, "--points value" with a leading '-', YAML output.
"$TOOL" measure --kind length --points "0,0,950;0,0,1050" --sigma-p 1 --samples 20000 --output "$WORK/rig.json" >/dev/null
check_json "$WORK/rig.json" 100 && pass "paper-rig z-segment" || fail "paper-rig z-segment"
"$TOOL" measure --kind length --points "-50,0,1000;50,0,1000" --method linear,ellipsoid --output "$WORK/rig.yml" >/dev/null
grep -q "ellipsoid:" "$WORK/rig.yml" && pass "yaml output, space form with a leading '-'" || fail "yaml output: $(head -5 "$WORK/rig.yml")"

# The other kinds run and report a value in their unit; calibration error from the shipped file.
"$TOOL" measure --kind area --points "0,0,1000;100,0,1000;0,100,1000" --method linear,interval-unscented --output "$WORK/area.json" >/dev/null
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['unit']=='mm^2' and abs(j['true_value']-5000)<1e-6" "$WORK/area.json" \
  && pass "area" || fail "area"
"$TOOL" measure --kind angle --points "100,0,1000;0,0,1000;0,100,1000" --method unscented,ellipsoid --output "$WORK/angle.json" >/dev/null
python3 -c "import json,sys,math; j=json.load(open(sys.argv[1])); assert j['unit']=='rad' and abs(j['true_value']-math.pi/2)<1e-9" "$WORK/angle.json" \
  && pass "angle" || fail "angle"
"$TOOL" measure --calib "$DATA/paper_rig.yml" --calib-cov --kind point-plane --points "100,0,900;50,-50,1000;150,-50,1000;100,50,1000" \
  --method linear,unscented --output "$WORK/plane.yml" >/dev/null
grep -q "calibration_error: 1" "$WORK/plane.yml" && pass "point-plane with calibration error" || fail "point-plane with calibration error"
"$TOOL" measure --kind polyline --points "0,0,1000;10,0,1000;10,10,1000;0,10,1000" --method linear --output "$WORK/poly.json" >/dev/null
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert abs(j['true_value']-30)<1e-9" "$WORK/poly.json" && pass "polyline" || fail "polyline"

# Point sampling's Gaussian-points check, both ways: the endoscope's x-segment at 40 mm with sigma_p = 1 px (check
# 0.31, below the limit 0.4) is not flagged and prints no warning; with 2 px (check 0.61: its mean is 0.09 sigma
# off a 10^6 Monte Carlo, samples/reproduce/reference/point_check_1e6.csv) the result is still written, status
# ok, flagged non_gaussian_points, with a one-line warning on stderr; the user's own limit silences it.
for case in "1 0 0.4" "2 1 0.4" "2 0 1"; do
  read -r sp flag limit <<<"$case"
  rc=0
  "$TOOL" measure --calib paper-endoscope --kind length "--points=-0.5,0,40;0.5,0,40" --sigma-p "$sp" --method point-sampling \
    --point-samples 5000 --max-point-skewness="$limit" --output "$WORK/check.json" >"$WORK/check.txt" 2>"$WORK/check.err" || rc=$?
  if [ "$rc" = 0 ] && python3 - "$WORK/check.json" "$flag" "$sp" <<'PY'
import json, sys
ps = json.load(open(sys.argv[1]))["methods"]["point-sampling"]
assert ps["status"] == "ok" and ps["sigma"] > 0 and ps["interval"][0] < ps["interval"][1], ps
assert ps["non_gaussian_points"] == int(sys.argv[2]), ps
assert (ps["point_skewness"] > 0.4) == (float(sys.argv[3]) > 1.5), ps
PY
  then
    if [ "$flag" = 1 ]; then
      [ "$(wc -l <"$WORK/check.err")" = 1 ] && grep -q "^stereo_uncertainty measure: warning: point-sampling: the points are not Gaussian (point_skewness 0.6[0-9] > --max-point-skewness 0.4)" "$WORK/check.err" \
        && pass "sigma_p $sp px: flagged, still returned, one-line warning" || fail "sigma_p $sp px: warning: $(cat "$WORK/check.err")"
    else
      [ ! -s "$WORK/check.err" ] && pass "sigma_p $sp px, limit $limit: not flagged, no warning" || fail "sigma_p $sp px: stderr $(cat "$WORK/check.err")"
    fi
  else
    fail "sigma_p $sp px, limit $limit: exit $rc, $(cat "$WORK/check.json" "$WORK/check.err")"
  fi
done
expect_error "negative skewness limit" "--max-point-skewness: must be a finite number >= 0" \
  "$TOOL" measure --kind length --points "0,0,1000;10,0,1000" --method point-sampling --max-point-skewness -1 --output "$WORK/out.json"

expect_error "wrong number of points" "--points: kind 'length' takes 2 points, got 3" \
  "$TOOL" measure --kind length --points "0,0,1000;1,0,1000;2,0,1000" --output "$WORK/out.json"
expect_error "too few plane points" "kind 'point-plane' takes 4 points, got 3" \
  "$TOOL" measure --kind point-plane --points "0,0,1000;1,0,1000;2,0,1000" --output "$WORK/out.json"
expect_error "coincident points" "--points: points 1 and 2 coincide" \
  "$TOOL" measure --kind length --points "0,0,1000;0,0,1000" --output "$WORK/out.json"
expect_error "collinear plane points" "collinear" \
  "$TOOL" measure --kind point-plane --points "0,50,1000;0,0,1000;10,0,1000;20,0,1000" --output "$WORK/out.json"
expect_error "probability 1" "--probability" "$TOOL" measure --kind length --points "0,0,1000;10,0,1000" --probability 1 --output "$WORK/out.json"
expect_error "probability 0" "--probability" "$TOOL" measure --kind length --points "0,0,1000;10,0,1000" --probability 0 --output "$WORK/out.json"
expect_error "unknown kind" "--kind: 'volume'" "$TOOL" measure --kind volume --points "0,0,1000;10,0,1000" --output "$WORK/out.json"
expect_error "bad method" "--method" "$TOOL" measure --kind length --points "0,0,1000;10,0,1000" --method exact --output "$WORK/out.json"
expect_error "malformed point" "point 2.*not x,y,z" "$TOOL" measure --kind length --points "0,0,1000;10,0" --output "$WORK/out.json"
expect_error "point not seen" "not seen by view" "$TOOL" measure --kind length --points "0,0,1000;0,0,-10" --output "$WORK/out.json"
expect_error "csv output refused" "measure writes .json, .yml \(.yaml\) or .xml, not .csv" "$TOOL" measure --kind length --points "0,0,1000;10,0,1000" --output "$WORK/out.csv"
# stereo_calib's calibration states no unit (its lengths are chessboard squares): no "mm" on its measurements.
SC="$DATA/stereo_calib_intrinsics.yml,$DATA/stereo_calib_extrinsics.yml"
"$TOOL" measure --calib "$SC" --kind length --points "0,0,20;2,0,20" --method linear --output "$WORK/sc_len.json" >"$WORK/sc_len.txt"
"$TOOL" measure --calib "$SC" --kind area --points "0,0,20;2,0,20;0,2,20" --method linear --output "$WORK/sc_area.json" >/dev/null
python3 -c "import json,sys; a=json.load(open(sys.argv[1]))['unit']; b=json.load(open(sys.argv[2]))['unit']; assert (a, b) == ('calibration_unit', 'calibration_unit^2'), (a, b)" \
  "$WORK/sc_len.json" "$WORK/sc_area.json" && grep -q "true value 2 the calibration's unit" "$WORK/sc_len.txt" \
  && pass "measure on a calibration without a unit says so" || fail "measure units on stereo_calib: $(head -1 "$WORK/sc_len.txt")"
if "$TOOL" measure --help | grep -q "usage: stereo_uncertainty measure"; then pass "measure --help"; else fail "measure --help"; fi
finish
