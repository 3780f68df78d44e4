# samples: the two programs of the paper's experiments in miniature (samples/pinhole_rig_point.cpp, Fig. 5-6;
# samples/prism_segment_interval.cpp, Fig. 8-9) run, print every method, and their numbers keep the paper's
# relations; bad arguments exit with status 2.
source "$(dirname "$0")/lib_e2e.sh"
BIN="$(dirname "$TOOL")"

# ---- the rig point: the methods agree on sigma within 3% (2e4 MC samples: s.e. of sigma 0.5%), bias < 0.1% of z
"$BIN/pinhole_rig_point" --z=2500 --sigma-p=1 --samples=20000 >"$WORK/point.txt"
python3 - "$WORK/point.txt" <<'PY' && pass "pinhole_rig_point: $(sed -n 3,5p "$WORK/point.txt" | awk '{printf "sigma_z %s ", $(NF-3)}')" || fail "pinhole_rig_point: $(cat "$WORK/point.txt")"
import sys
rows = {}
for line in open(sys.argv[1]).read().splitlines()[2:]:
    name, numbers = line[:15].strip(), [float(v) for v in line[15:].split()]
    rows[name] = numbers  # mean z, bias z, sigma x, y, z, 3 semi-axes
assert sorted(rows) == ["linearization", "monte carlo", "unscented"], rows
mc = rows["monte carlo"]
for name in ("linearization", "unscented"):
    for a in (2, 3, 4):
        assert abs(rows[name][a] / mc[a] - 1) < 0.03, (name, a, rows[name][a], mc[a])
for name, r in rows.items():
    assert abs(r[0] - 2500) < 2.5 and abs(r[1]) < 2.5, (name, r)  # the mean and the bias: below 0.1% of z
    assert r[5] >= r[6] >= r[7] > 0, (name, r)                    # semi-axes, largest first
PY

# ---- the prism segment at z = 25 mm: UT + interval analysis encloses Monte Carlo's percentile interval (to 3
# standard errors); the UT's E[r] is within 0.25 sigma and its sigma within 20% of Monte Carlo's (the claims of
# StereoUncertainty_MeasurementPropagator.paperSegmentExperimentOnEndoscope; observed: x +6%, z +0.4%).
for axis in x z; do
  "$BIN/prism_segment_interval" --z=25 --axis=$axis --sigma-p=0.3 --samples=20000 >"$WORK/segment_$axis.txt"
  python3 - "$WORK/segment_$axis.txt" <<'PY' && pass "prism_segment_interval --axis=$axis: $(grep interval "$WORK/segment_$axis.txt" | tail -1)" \
    || fail "prism_segment_interval --axis=$axis: $(cat "$WORK/segment_$axis.txt")"
import re, sys
rows = {}
for line in open(sys.argv[1]).read().splitlines()[2:]:
    name = line[:23].strip()
    rows[name] = [float(v) for v in re.findall(r"-?\d+\.\d+", line[23:])]  # mean, bias, sigma, lower, upper[, se]
assert sorted(rows) == ["UT + interval analysis", "linearization", "monte carlo", "unscented"], rows
mc, ut, ia = rows["monte carlo"], rows["unscented"], rows["UT + interval analysis"]
assert len(mc) == 7, mc
assert abs(ut[0] - mc[0]) < 0.25 * mc[2] and abs(ut[2] / mc[2] - 1) < 0.2, (ut, mc)
assert ia[3] <= mc[3] + 3 * mc[5] and ia[4] >= mc[4] - 3 * mc[6], (ia, mc)
assert ia[3] < 1 < ia[4]
PY
done

# ---- bad arguments: exit status 2
for args in "--sigma-p=-1" "--samples=1"; do
  rc=0; "$BIN/pinhole_rig_point" $args >/dev/null 2>&1 || rc=$?
  [ "$rc" -eq 2 ] && pass "pinhole_rig_point $args: exit 2" || fail "pinhole_rig_point $args: exit $rc"
done
for args in "--axis=y" "--probability=1"; do
  rc=0; "$BIN/prism_segment_interval" $args >/dev/null 2>&1 || rc=$?
  [ "$rc" -eq 2 ] && pass "prism_segment_interval $args: exit 2" || fail "prism_segment_interval $args: exit $rc"
done
rc=0; "$BIN/pinhole_rig_point" --z=-100 >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] && pass "pinhole_rig_point behind the cameras: exit 2" || fail "pinhole_rig_point --z=-100: exit $rc"
finish
