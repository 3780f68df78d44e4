# project then triangulate on the built-in paper-rig and on the shipped stereo_calib files: noise-free
# points come back to 1e-6 mm (the issue's bound), with both option syntaxes.
source "$(dirname "$0")/lib_e2e.sh"

cat >"$WORK/points.csv" <<CSV
x,y,z
100,0,1000
-150,120,1500
400,-300,2500
100,0,3000
-0.5,0,2000
CSV

for calib in paper-rig "$DATA/paper_rig_intrinsics.yml,$DATA/paper_rig_extrinsics.yml" "$DATA/paper_rig.yml"; do
  "$TOOL" project --calib "$calib" --points "$WORK/points.csv" --output "$WORK/pix.csv"
  "$TOOL" triangulate --calib="$calib" --points="$WORK/pix.csv" --output="$WORK/xyz.csv"
  d=$(max_abs_diff "$WORK/points.csv" "$WORK/xyz.csv" x,y,z)
  if python3 -c "import sys; sys.exit(0 if $d < 1e-6 else 1)"; then pass "round trip on $calib: max error $d mm"
  else fail "round trip on $calib: max error $d mm"; fi
  if [ "$(column_values "$WORK/xyz.csv" status | sort -u)" = "ok" ]; then pass "all statuses ok ($calib)"
  else fail "statuses on $calib: $(column_values "$WORK/xyz.csv" status | tr '\n' ' ')"; fi
done

# The same through YAML and JSON outputs (cv::FileStorage), read back with Python.
"$TOOL" project --points "$WORK/points.csv" --output "$WORK/pix.json"
python3 - "$WORK/pix.json" "$WORK/pix.csv" <<'PY' && pass "json output matches csv" || fail "json output differs from csv"
import csv, json, sys
j = json.load(open(sys.argv[1]))["points"]
c = list(csv.DictReader(open(sys.argv[2])))
assert len(j) == len(c)
for a, b in zip(j, c):
    assert a["status"] == b["status"]
    for k in ("u1", "v1", "u2", "v2"):
        assert abs(a[k] - float(b[k])) < 1e-9, (k, a[k], b[k])
PY
"$TOOL" triangulate --points "$WORK/pix.csv" --output "$WORK/xyz.yml" 2>"$WORK/tri.err"
grep -q "the covariance columns are for sigma_p = 1 px" "$WORK/tri.err" && pass "triangulate says it assumes sigma_p = 1 px" \
  || fail "no note about the default sigma_p: $(cat "$WORK/tri.err")"
"$TOOL" triangulate --points "$WORK/pix.csv" --sigma-p 0.5 --output "$WORK/xyz2.yml" 2>"$WORK/tri2.err"
[ ! -s "$WORK/tri2.err" ] && pass "no note with --sigma-p" || fail "note with --sigma-p: $(cat "$WORK/tri2.err")"
grep -q "status: ok" "$WORK/xyz.yml" && pass "yaml output" || fail "yaml output: $(head -5 "$WORK/xyz.yml")"

# A point behind the cameras and one outside both images get statuses; the other rows still get results.
printf 'x,y,z\n0,0,-1000\n100,0,2000\n5000,0,1000\n' >"$WORK/bad.csv"
"$TOOL" project --points "$WORK/bad.csv" --output "$WORK/bad_pix.csv"
st=$(column_values "$WORK/bad_pix.csv" status | tr '\n' ' ')
[ "$st" = "behind_view ok outside_image " ] && pass "per-row statuses: $st" || fail "per-row statuses: $st"
# The same as JSON: valid JSON (no NaN literal), the failed row without its missing values.
"$TOOL" project --points "$WORK/bad.csv" --output "$WORK/bad_pix.json"
python3 - "$WORK/bad_pix.json" <<'PY' && pass "failed rows in valid JSON" || fail "failed rows in JSON"
import json, sys
rows = json.load(open(sys.argv[1]), parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))["points"]
assert rows[0] == {"status": "behind_view"}, rows[0]
assert rows[1]["status"] == "ok" and "u1" in rows[1]
PY
finish
