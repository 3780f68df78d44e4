# The main job: the reproduction runs on the built-in systems, writes every figure's CSV and PNG, and the
# README's table is what it prints (numbers within what floating point can move; see readme_table.py).
source "$(dirname "$0")/lib_e2e.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
if "$PY" "$ROOT/samples/reproduce/reproduce.py" --tool "$TOOL" --out "$WORK/out" >"$WORK/log.txt" 2>&1; then
  pass "reproduce.py ran: $(tail -1 "$WORK/log.txt")"
else
  fail "reproduce.py: $(tail -5 "$WORK/log.txt")"
fi
for f in fig5_point_ellipses fig6_sigma_z fig7_mahalanobis fig8_segment_intervals fig9_segment_histograms fig10_kappa \
         fig11_point_sampling_errors; do
  [ -s "$WORK/out/$f.png" ] && pass "$f.png" || fail "$f.png missing"
done
# The committed 10^6-sample Monte Carlo reference is reproducible: its first row (the endoscope's x-segment at
# 10 mm) rerun with the script's fixed seed gives the stored figures to within 0.1 of their standard errors (a
# different seed moves them by ~1; floating-point changes in the triangulation, far less).
"$PY" "$ROOT/samples/reproduce/mc_reference.py" segments --tool "$TOOL" --only 0 >"$WORK/ref0.json" 2>"$WORK/ref0.err" \
  && "$PY" - "$WORK/ref0.json" "$ROOT/samples/reproduce/reference/mc_segments_1e6.csv" <<'PY' \
  && pass "10^6 Monte Carlo reference: row 0 reproduced" || fail "10^6 reference row 0: $(cat "$WORK/ref0.err")"
import csv, json, sys
new = json.load(open(sys.argv[1]))
old = next(csv.DictReader(open(sys.argv[2])))
assert (old["system"], old["orientation"], float(old["z"])) == (new["system"], new["orientation"], new["z"]), old
for k in ("mean", "sigma", "lower", "upper"):
    assert abs(float(old[k]) - new[k]) <= 0.1 * float(old["stderr_" + k]), (k, old[k], new[k])
PY
"$PY" "$ROOT/samples/reproduce/readme_table.py" check "$ROOT/README.md" "$WORK/out/summary.json" >"$WORK/check.txt" 2>&1 \
  && pass "$(tail -1 "$WORK/check.txt")" || fail "README table: $(cat "$WORK/check.txt")"
finish
