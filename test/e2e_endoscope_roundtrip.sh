# project then triangulate on the built-in paper-endoscope and on the shipped prism file, with both costs:
# noise-free points come back to 1e-6 mm; u1,v1,u2,v2 are the two channels' pixels on the one sensor.
source "$(dirname "$0")/lib_e2e.sh"

cat >"$WORK/points.csv" <<CSV
x,y,z
0,0,10
1.5,-1,20
-3,2,30
0,0,40
CSV

for calib in paper-endoscope "$DATA/paper_endoscope.yml"; do
  for cost in default reprojection ray-distance; do
    "$TOOL" project --calib "$calib" --points "$WORK/points.csv" --output "$WORK/pix.csv"
    "$TOOL" triangulate --calib="$calib" --cost "$cost" --sigma-p=0.3 --points="$WORK/pix.csv" --output="$WORK/xyz.csv"
    d=$(max_abs_diff "$WORK/points.csv" "$WORK/xyz.csv" x,y,z)
    if python3 -c "import sys; sys.exit(0 if $d < 1e-6 else 1)"; then pass "round trip on $calib, cost $cost: max error $d mm"
    else fail "round trip on $calib, cost $cost: max error $d mm"; fi
  done
done
# Channel 1 is the left half of the sensor (u < 960), channel 2 the right half.
python3 - "$WORK/pix.csv" <<'PY' && pass "channels on their halves" || fail "channel halves"
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    assert float(r["u1"]) < 960 <= float(r["u2"]), r
PY
finish
