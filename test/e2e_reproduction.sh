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
"$PY" "$ROOT/samples/reproduce/readme_table.py" check "$ROOT/README.md" "$WORK/out/summary.json" >"$WORK/check.txt" 2>&1 \
  && pass "$(tail -1 "$WORK/check.txt")" || fail "README table: $(cat "$WORK/check.txt")"
finish
