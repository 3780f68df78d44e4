# The main job runs on the built-in rig and prints a row per point with status ok.
source "$(dirname "$0")/lib_e2e.sh"
"$TOOL" demo --trials 200 >"$WORK/demo.txt"
cat "$WORK/demo.txt"
rows=$(grep -cE '^\([-0-9.]+, [-0-9.]+, [-0-9.]+\) +ok ' "$WORK/demo.txt" || true)
[ "$rows" -eq 6 ] && pass "demo prints 6 ok rows" || fail "demo printed $rows ok rows, expected 6"
finish
