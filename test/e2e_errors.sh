# Bad input: a one-line message on stderr, a non-zero exit, and no output file left behind.
source "$(dirname "$0")/lib_e2e.sh"

printf 'x,y,z\n100,0,1000\n' >"$WORK/points.csv"
printf 'x,y,z\n100,abc,1000\n' >"$WORK/nonnumeric.csv"
printf 'x,y,z\n100,0\n' >"$WORK/short.csv"
printf 'x,y\n100,0\n' >"$WORK/missingcol.csv"
printf '%%YAML:1.0\nM1: [1, 2\n' >"$WORK/malformed.yml"
cat >"$WORK/intr.yml" <<YML
%YAML:1.0
---
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 4166.7, 0., 800., 0., 4166.7, 600., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0.1, 0., 0., 0., 0. ]
M2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 4166.7, 0., 800., 0., 4166.7, 600., 0., 0., 1. ]
YML
cat >"$WORK/extr.yml" <<YML
%YAML:1.0
---
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 2
   cols: 1
   dt: d
   data: [ -200., 0. ]
YML

expect_error "unknown option" "unknown option '--bogus'" "$TOOL" project --points "$WORK/points.csv" --output "$WORK/out.csv" --bogus 1
expect_error "missing required option" "missing required option '--output" "$TOOL" project --points "$WORK/points.csv"
expect_error "unknown subcommand" "unknown subcommand" "$TOOL" frobnicate
expect_error "non-numeric cell" "nonnumeric.csv:2: column 'y': 'abc' is not a number" "$TOOL" project --points "$WORK/nonnumeric.csv" --output "$WORK/out.csv"
expect_error "wrong column count" "short.csv:2: 2 columns, expected 3" "$TOOL" project --points "$WORK/short.csv" --output "$WORK/out.csv"
expect_error "missing column" "missing column 'z'" "$TOOL" project --points "$WORK/missingcol.csv" --output "$WORK/out.csv"
expect_error "missing input file" "cannot open" "$TOOL" project --points "$WORK/nope.csv" --output "$WORK/out.csv"
expect_error "unknown output format" "unknown output format" "$TOOL" project --points "$WORK/points.csv" --output "$WORK/out.txt"
# One message that lists what the subcommand writes (point listed .csv as valid, then refused x.csv).
expect_error "point: .txt" "out.txt: unknown output format '.txt': point writes .json, .yml \(.yaml\) or .xml$" \
  "$TOOL" point --point 0,0,2000 --output "$WORK/out.txt"
# NaN / Inf in an option's numbers: refused like --sigma-p nan. sweep used to write a cell of a NaN x (and of
# --z inf) with status outside_image, measure called an Inf point "coincident" with another.
expect_error "sweep: --x nan" "^stereo_uncertainty sweep: --x: 'nan' is not a finite number$" \
  "$TOOL" sweep --z 2000 --x nan --output "$WORK/out.csv"
expect_error "sweep: --z inf" "^stereo_uncertainty sweep: --z: 'inf' is not a finite number$" \
  "$TOOL" sweep --z inf --output "$WORK/out.csv"
expect_error "sweep: --z range to inf" "^stereo_uncertainty sweep: --z: 'inf' is not a finite number$" \
  "$TOOL" sweep --z 1000:inf:500 --output "$WORK/out.csv"
expect_error "measure: an Inf point" "^stereo_uncertainty measure: --points \(point 1\): 'inf' is not a finite number$" \
  "$TOOL" measure --kind length --points "inf,0,2000;100,0,2000" --output "$WORK/out.json"
expect_error "point: a NaN point" "^stereo_uncertainty point: --point: 'nan' is not a finite number$" \
  "$TOOL" point --point nan,0,2000 --output "$WORK/out.json"
expect_error "malformed calibration file" "malformed.yml" "$TOOL" project --calib "$WORK/malformed.yml" --points "$WORK/points.csv" --output "$WORK/out.csv"
expect_error "missing calibration file" "nothere.yml" "$TOOL" project --calib "$WORK/nothere.yml" --points "$WORK/points.csv" --output "$WORK/out.csv"
expect_error "missing node D2" "intr.yml.*D2" "$TOOL" project --calib "$WORK/intr.yml,$WORK/extr.yml" --points "$WORK/points.csv" --output "$WORK/out.csv"
cp "$WORK/intr.yml" "$WORK/intr2.yml"
cat >>"$WORK/intr2.yml" <<YML
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0.1, 0., 0., 0., 0. ]
YML
expect_error "wrong shape of T" "extr.yml.*'T'.*2x1" "$TOOL" project --calib "$WORK/intr2.yml,$WORK/extr.yml" --points "$WORK/points.csv" --output "$WORK/out.csv"
expect_error "unknown built-in" "paper-rig" "$TOOL" project --calib paper-rigg --points "$WORK/points.csv" --output "$WORK/out.csv"
expect_error "bad sigma" "--sigma-p" "$TOOL" triangulate --sigma-p=-1 --points "$WORK/points.csv" --output "$WORK/out.csv"
expect_error "output into a missing directory" "out.csv" "$TOOL" project --points "$WORK/points.csv" --output "$WORK/nodir/out.csv"

# --help works on every subcommand and exits 0.
for cmd in project triangulate demo; do
  if "$TOOL" "$cmd" --help | grep -q "usage: stereo_uncertainty $cmd"; then pass "$cmd --help"; else fail "$cmd --help"; fi
done
finish
