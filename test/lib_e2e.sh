# Shared by the end-to-end tests: sourced with the tool's path, the repository root and a scratch directory.
set -euo pipefail
TOOL="$1"
ROOT="$2"
WORK="$3"
rm -rf "$WORK"
mkdir -p "$WORK"
DATA="$ROOT/samples/data"
FAILURES=0
PASSES=0

pass() { PASSES=$((PASSES + 1)); echo "ok: $*"; }
fail() { FAILURES=$((FAILURES + 1)); echo "FAIL: $*"; }

# expect_error NAME PATTERN CMD...: the command exits non-zero, prints exactly one line on stderr that
# contains PATTERN (grep -E), and leaves no file named $WORK/out.* behind.
expect_error() {
  local name="$1" pattern="$2"; shift 2
  rm -f "$WORK"/out.* "$WORK"/.out.*
  local rc=0
  "$@" >"$WORK/stdout" 2>"$WORK/stderr" || rc=$?
  local lines; lines=$(wc -l <"$WORK/stderr")
  if [ "$rc" -eq 0 ]; then fail "$name: exit status 0, expected an error"; return; fi
  if [ "$lines" -ne 1 ]; then fail "$name: $lines lines on stderr, expected 1: $(cat "$WORK/stderr")"; return; fi
  if ! grep -qE -- "$pattern" "$WORK/stderr"; then fail "$name: message '$(cat "$WORK/stderr")' lacks /$pattern/"; return; fi
  if ls "$WORK"/out.* "$WORK"/.out.* >/dev/null 2>&1; then fail "$name: left an output file behind"; return; fi
  pass "$name: $(cat "$WORK/stderr")"
}

# max_abs_diff A.csv B.csv COLS: the largest |a - b| over the named columns (both files have headers).
max_abs_diff() {
  python3 - "$1" "$2" "$3" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
cols = sys.argv[3].split(',')
assert len(a) == len(b), "row counts differ: %d vs %d" % (len(a), len(b))
print(max(abs(float(r[c]) - float(s[c])) for r, s in zip(a, b) for c in cols))
PY
}

# column_values FILE COL: the values of one column, one per line.
column_values() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    print(r[sys.argv[2]])
PY
}

finish() {
  echo "$PASSES passed, $FAILURES failed"
  [ "$FAILURES" -eq 0 ]
}
