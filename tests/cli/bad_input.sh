#!/usr/bin/env bash
# Bad input: non-zero exit, one line on stderr naming the file and the
# problem, and no output file left behind.
source "$(dirname "$0")/lib.sh"
O="$WORK/out.vtu"
expect_exit 1 "missing file" "$O" "nosuch.stl" -- "$TTHEX" mesh "$WORK/nosuch.stl" -o "$O"
expect_exit 2 "unknown --tets extension" "$O" "\.xyz" -- "$TTHEX" mesh "$DATA/cube.off" -o "$O" --tets "$WORK/t.xyz"
cp "$DATA/cube.off" "$WORK/cube.xyz"
expect_exit 2 "unknown surface extension" "$O" "cube\.xyz" -- "$TTHEX" mesh "$WORK/cube.xyz" -o "$O"
expect_exit 2 "unknown output extension" "$WORK/out.foo" "out\.foo" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/out.foo"
: > "$WORK/empty.stl"; : > "$WORK/empty.off"
expect_refusal "empty STL" "$O" "empty\.stl" -- "$TTHEX" mesh "$WORK/empty.stl" -o "$O"
expect_refusal "empty OFF" "$O" "empty\.off" -- "$TTHEX" mesh "$WORK/empty.off" -o "$O"
head -c 2000 "$DATA/hinge.stl" > "$WORK/trunc.stl"
expect_refusal "truncated ASCII STL" "$O" "trunc\.stl" -- "$TTHEX" mesh "$WORK/trunc.stl" -o "$O"
head -n 20 "$DATA/joint.off" > "$WORK/trunc.off"
expect_refusal "truncated OFF" "$O" "trunc\.off" -- "$TTHEX" mesh "$WORK/trunc.off" -o "$O"
sed '5s/.*/1.0 banana 2.0/' "$DATA/cube.off" > "$WORK/garbled.off"
expect_refusal "garbled OFF" "$O" "garbled\.off" -- "$TTHEX" mesh "$WORK/garbled.off" -o "$O"
sed '5s/.*/nan 0 0/' "$DATA/cube.off" > "$WORK/nan.off"
expect_refusal "NaN coordinate" "$O" "nan\.off" -- "$TTHEX" mesh "$WORK/nan.off" -o "$O"
sed '5s/.*/inf 0 0/' "$DATA/cube.off" > "$WORK/inf.off"
expect_refusal "inf coordinate" "$O" "inf\.off" -- "$TTHEX" mesh "$WORK/inf.off" -o "$O"
head -c 300 /dev/urandom > "$WORK/garbage.stl"
expect_refusal "binary garbage STL" "$O" "garbage\.stl" -- "$TTHEX" mesh "$WORK/garbage.stl" -o "$O"
expect_exit 1 "open surface" "$O" "cylinder\.off.*(open|border).*136" -- "$TTHEX" mesh "$DATA/cylinder.off" -o "$O"
expect_refusal "self-intersecting surface" "$O" "bones\.off.*self-intersect" -- "$TTHEX" mesh "$DATA/bones.off" -o "$O"
expect_exit 1 "output folder missing" "" "nodir" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/nodir/out.vtu"
expect_exit 2 "bad number" "$O" "max-volume" -- "$TTHEX" mesh "$DATA/cube.off" -o "$O" --max-volume abc
expect_exit 2 "unknown option" "$O" "frobnicate" -- "$TTHEX" mesh "$DATA/cube.off" -o "$O" --frobnicate
expect_exit 2 "unknown smoothing method" "$O" "banana" -- "$TTHEX" mesh "$DATA/cube.off" -o "$O" --smooth banana
expect_refusal "negative iterations" "$O" "iterations" -- "$TTHEX" mesh "$DATA/cube.off" -o "$O" --smooth opt --iterations -1
G="$WORK/gen.tth"
expect_exit 2 "generate: unknown kind" "$G" "sphere" -- "$TTHEX" generate sphere -o "$G"
expect_exit 2 "generate: bad --n" "$G" "n: not a whole number: 'x'" -- "$TTHEX" generate box --n 3,x,3 -o "$G"
expect_exit 2 "generate: zero count" "$G" "n: must be in \[1, 10000\], got '0'" -- "$TTHEX" generate box --n 0,3,3 -o "$G"
expect_exit 2 "generate: zero rings" "$G" "rings: must be" -- "$TTHEX" generate cylinder --rings 0 -o "$G"
expect_exit 2 "generate: negative radius" "$G" "radius: must be > 0" -- "$TTHEX" generate cylinder --radius -1 -o "$G"
expect_refusal "dice a surface" "$O" "cube\.off" -- "$TTHEX" dice "$DATA/cube.off" -o "$O"
expect_exit 2 "dice: unknown centroid placement" "$O" "volume or shape, got 'incentre'" -- "$TTHEX" dice "$DATA/sphere_tets.mesh" -o "$O" --centroid incentre
expect_exit 1 "info missing file" "" "nosuch\.vtu" -- "$TTHEX" info "$WORK/nosuch.vtu"
# an existing output file is not clobbered by a failed run
echo keep > "$O"
"$TTHEX" mesh "$DATA/cylinder.off" -o "$O" >/dev/null 2>&1
check "failed run keeps an existing output" [ "$(cat "$O")" = keep ]
finish
