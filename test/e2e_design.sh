# design and the error budget: `design` on the paper rig (baseline, toe-in) and the canonical endoscope (prism
# angle, glass index) improves the criterion, its Monte Carlo check agrees, the maps CSV has one row per
# point; `point --budget` / `measure --budget` write shares that sum to one; bad designs are one-line errors.
source "$(dirname "$0")/lib_e2e.sh"

"$TOOL" design --system rig --vary baseline=100:600,toe_in=0:0.5 --volume=-80:80:2,-80:80:2,1000:3000:3 \
  --sigma-p 0.5 --samples 20000 --maps-output "$WORK/rig_maps.csv" --model-output "$WORK/rig_opt.yml" \
  --output "$WORK/rig.json" >/dev/null
python3 - "$WORK/rig.json" "$WORK/rig_maps.csv" <<'PY' && pass "rig design" || fail "rig design"
import csv, json, sys
j = json.load(open(sys.argv[1]))
assert j["system"] == "rig" and j["volume_points"] == 12, j
assert j["before"]["feasible"] == 1 and j["after"]["feasible"] == 1
assert j["after"]["criterion"] < 0.5 * j["before"]["criterion"], (j["before"], j["after"])
v = {x["name"]: x for x in j["variables"]}
assert 100 <= v["baseline"]["optimum"] <= 600 and 0 <= v["toe_in"]["optimum"] <= 0.5
assert set(j["sensitivities"]) == {"baseline", "toe_in"}
mc = j["monte_carlo"]
assert mc["agrees"] == 1 and abs(mc["monte_carlo"] - mc["predicted"]) <= 0.02 * mc["predicted"] + 4 * mc["stderr"], mc
assert j["optimized_design"]["baseline"] == v["baseline"]["optimum"]
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 12 and all(r["status"] == "ok" for r in rows)
assert abs(max(float(r["optimized"]) for r in rows) - j["after"]["criterion"]) <= 1e-12 * j["after"]["criterion"]
print("rig: %.4f -> %.4f mm, MC %.4f" % (j["before"]["criterion"], j["after"]["criterion"], mc["monte_carlo"]))
PY

# The optimized system as a calibration: its sigma_z at the worst point is the design's criterion.
python3 - "$WORK/rig.json" "$WORK/rig_maps.csv" >"$WORK/worst.txt" <<'PY'
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
w = max(rows, key=lambda r: float(r["optimized"]))
print("%s,%s,%s %.17g" % (w["x"], w["y"], w["z"], j["after"]["criterion"]))
PY
read -r WORST CRIT <"$WORK/worst.txt"
"$TOOL" point --calib "$WORK/rig_opt.yml" --point "$WORST" --sigma-p 0.5 --method linear --output "$WORK/opt_point.json" \
  >"$WORK/opt_point.txt"
# The design's lengths are mm, and the written calibration says so (its unit node).
grep -q "^point (.*) mm on .*rig_opt.yml" "$WORK/opt_point.txt" && pass "--model-output states its unit (mm)" \
  || fail "--model-output: unit not stated: $(head -1 "$WORK/opt_point.txt")"
python3 -c "
import json; s = json.load(open('$WORK/opt_point.json'))['methods']['linear']['sigma'][2]
assert abs(s - $CRIT) <= 1e-6 * $CRIT, (s, $CRIT)" && pass "--model-output is the optimized system" \
  || fail "--model-output: sigma_z at the worst point differs from the criterion"

"$TOOL" design --system=endoscope --vary=prism_angle=0.45:0.85,glass_index=1.45:1.95 --volume=-2:2:2,-2:2:2,15:30:2 \
  --sigma-p=0.3 --samples=0 --output "$WORK/endo.yml" >/dev/null
grep -q "active_constraints" "$WORK/endo.yml" && grep -q "not_visible" "$WORK/endo.yml" \
  && pass "endoscope design (yml)" || fail "endoscope design"

"$TOOL" point --point 100,-50,1500 --calib "$DATA/paper_rig.yml" --calib-cov --method linear \
  --budget "$WORK/budget.csv" --output "$WORK/point.json" >/dev/null
python3 - "$WORK/point.json" "$WORK/budget.csv" <<'PY' && pass "point --budget" || fail "point --budget"
import csv, json, sys
b = json.load(open(sys.argv[1]))["budget"]
assert b["outputs"] == ["x", "y", "z"] and b["output_unit"] == "mm"
for a in range(3):
    s = sum(g["variance"][a] for g in b["groups"]) + b["correlation"][a]
    assert abs(s - b["total"][a]) <= 1e-9 * b["total"][a], (a, s, b["total"][a])
units = {i["name"]: i["unit"] for i in b["inputs"]}
assert units["view0.u"] == "px" and units["view1.rx"] == "mrad" and units["view1.tx"] == "mm", units
rows = [r for r in csv.DictReader(open(sys.argv[2])) if r["output"] == "z" and r["group"] not in ("total", "correlation")]
assert abs(sum(float(r["share"]) for r in rows) - 1) < 1e-9
PY

"$TOOL" measure --kind length --points "0,0,1500;100,0,1500" --method linear --budget --output "$WORK/measure.json" \
  >"$WORK/measure.txt"
grep -q "error budget" "$WORK/measure.txt" && python3 -c "
import json, sys; b = json.load(open('$WORK/measure.json'))['budget']
assert b['outputs'] == ['length'] and abs(sum(g['share'][0] for g in b['groups']) - 1) < 1e-9" \
  && pass "measure --budget" || fail "measure --budget"

expect_error "volume not visible" "no feasible design.*not_visible" "$TOOL" design --system rig \
  --vary baseline=100:600,toe_in=0:0.5 --volume=-80:80:2,-80:80:2,-3000:-1000:2 --samples 0 --output "$WORK/out.json"
expect_error "total internal reflection everywhere" "no feasible design.*total_internal_reflection" "$TOOL" design \
  --system endoscope --vary prism_angle=1.0:1.3,glass_index=1.8:1.95 --volume=-2:2:2,-2:2:2,15:30:2 --samples 0 \
  --output "$WORK/out.json"
expect_error "inverted bounds" "'baseline'.*inverted" "$TOOL" design --system rig --vary baseline=600:100 \
  --volume=-80:80:2,-80:80:2,1000:3000:2 --output "$WORK/out.json"
expect_error "unknown parameter" "is not a parameter of the rig" "$TOOL" design --system rig --vary baseline=100:600 \
  --fixed base=3 --volume=-80:80:2,-80:80:2,1000:3000:2 --output "$WORK/out.json"
expect_error "whole-pixel parameter" "image_width" "$TOOL" design --system rig --vary image_width=800:1600 \
  --volume=-80:80:2,-80:80:2,1000:3000:2 --output "$WORK/out.json"
expect_error "bad system" "--system" "$TOOL" design --system tripod --vary baseline=1:2 --volume=0:0:1,0:0:1,1000:1000:1 \
  --output "$WORK/out.json"
expect_error "bad volume" "--volume" "$TOOL" design --system rig --vary baseline=100:600 --volume=0:1,0:0:1,1:2:2 \
  --output "$WORK/out.json"
finish
