#!/usr/bin/env bash
# The command line of every command (docs/cli.md, "Exit status, checks and
# outputs"): values parsed whole and finite, ranges, conflicts and options
# that would be ignored refused, every path checked before anything is read,
# exit 2 for usage errors, 1 for runtime failures, 3 for verify's failure,
# and no file left behind by a failed run, side outputs included.
source "$(dirname "$0")/lib.sh"
CUBE="$DATA/cube.off" OPEN="$DATA/cylinder.off"
"$TTHEX" generate plate -o "$WORK/plate.tth" >/dev/null
"$TTHEX" generate box --n 4,2,2 -o "$WORK/box.tth" >/dev/null
"$TTHEX" generate box --n 1,1,1 -o "$WORK/one.tth" >/dev/null
"$TTHEX" mesh "$CUBE" -o "$WORK/cube.tth" --keep-surface --no-smooth --tets "$WORK/tets.vtu" >/dev/null
PLATE="$WORK/plate.tth" BOX="$WORK/box.tth" HEX="$WORK/cube.tth" TETS="$WORK/tets.vtu"
# files that exist but that no reader takes: a check that passes on them
# before the error about them shows that it ran before the read
head -c 3000 /dev/urandom > "$WORK/garbage.vtu"; GARBAGE="$WORK/garbage.vtu"
mkdir -p "$WORK/folder.vtu" "$WORK/folder.off"; cp "$CUBE" "$WORK/cube.xyz"
# refuse CODE NAME PATTERN CMD...: exit CODE, one stderr line matching
# PATTERN, and nothing written into $O (a fresh folder the command writes to)
refuse() {
  local code="$1" name="$2" pat="$3"; shift 3
  expect_exit "$code" "$name" "" "$pat" -- "$@"
  check "$name: nothing written" empty "$O"
}
new() { O=$(fresh); }

echo "# tthex itself"
new; refuse 2 "no command" "usage: tthex COMMAND.*tthex --help" "$TTHEX"
new; refuse 2 "unknown command" "unknown command 'meshh'" "$TTHEX" meshh
check "tthex --help exits 0" bash -c "'$TTHEX' --help >/dev/null"
for c in mesh dice smooth quality coarsen export verify generate convert info; do
  check "tthex $c --help exits 0 and gives the exit status" bash -c "'$TTHEX' $c --help | grep -q '^Exit status: 0 done'"
done
check "tthex help mesh = tthex mesh --help" bash -c "diff <('$TTHEX' help mesh) <('$TTHEX' mesh --help)"

echo "# mesh"
# the cube's own 12 triangles (--keep-surface): these checks are about the
# options and the outputs, and stay fast
M=("$TTHEX" mesh "$CUBE" --keep-surface)
new; refuse 2 "--edge-size 0" "edge-size: must be > 0, got '0'" "${M[@]}" -o "$O/x.vtu" --edge-size 0
new; refuse 2 "--max-volume 0" "max-volume: must be > 0" "${M[@]}" -o "$O/x.vtu" --max-volume 0
new; refuse 2 "--edge-size nan" "edge-size: not a finite number: 'nan'" "${M[@]}" -o "$O/x.vtu" --edge-size nan
new; refuse 2 "--max-volume inf" "max-volume: not a finite number: 'inf'" "${M[@]}" -o "$O/x.vtu" --max-volume inf
new; refuse 2 "--max-volume -inf" "max-volume: not a finite number" "${M[@]}" -o "$O/x.vtu" --max-volume -inf
new; refuse 2 "--radius-edge 1.2x" "radius-edge: not a finite number: '1.2x'" "${M[@]}" -o "$O/x.vtu" --radius-edge 1.2x
new; refuse 2 "--radius-edge 1e (no exponent)" "radius-edge: not a finite number: '1e'" "${M[@]}" -o "$O/x.vtu" --radius-edge 1e
new; refuse 2 "--max-volume 1e999" "max-volume: number out of range" "${M[@]}" -o "$O/x.vtu" --max-volume 1e999
new; refuse 2 "--radius-edge 0.5" "radius-edge: must be 0 or >= 1" "${M[@]}" -o "$O/x.vtu" --radius-edge 0.5
new; refuse 2 "--min-dihedral 70" "min-dihedral: must be in \[0, 70\)" "${M[@]}" -o "$O/x.vtu" --min-dihedral 70
new; refuse 2 "--min-dihedral with --radius-edge 0" "radius-edge 0" "${M[@]}" -o "$O/x.vtu" --radius-edge 0 --min-dihedral 10
new; refuse 2 "--max-dihedral 60, before the (open) surface is read" "max-dihedral: must be 0 or in \(70.6, 180\)" \
  "$TTHEX" mesh "$OPEN" -o "$O/x.vtu" --max-dihedral 60
new; refuse 2 "--max-dihedral 180" "max-dihedral" "${M[@]}" -o "$O/x.vtu" --max-dihedral 180
new; refuse 2 "--max-volume with --edge-size" "max-volume and --edge-size cannot be combined" "${M[@]}" -o "$O/x.vtu" --max-volume 1 --edge-size 1
new; refuse 2 "--no-smooth with --smooth" "no-smooth and --smooth" "${M[@]}" -o "$O/x.vtu" --no-smooth --smooth iso
new; refuse 2 "--no-smooth with --iterations" "no-smooth and --iterations" "${M[@]}" -o "$O/x.vtu" --no-smooth --iterations 3
new; refuse 2 "--iterations 2.5" "iterations: not a whole number" "${M[@]}" -o "$O/x.vtu" --iterations 2.5
new; refuse 2 "-o x.inp points to tthex export" "x\.inp: unknown format '\.inp'.*tthex export" "${M[@]}" -o "$O/x.inp"
new; refuse 2 "-o without extension" "no extension" "${M[@]}" -o "$O/x"
new; refuse 2 "--tets .tth" "t\.tth: unknown format" "${M[@]}" -o "$O/x.vtu" --tets "$O/t.tth"
new; refuse 2 "--json names the main output" "named by both" "${M[@]}" -o "$O/x.vtu" --json "$O/x.vtu"
new; refuse 2 "--json without its value" "json needs a value \(FILE\), got the option '--quality'" "${M[@]}" -o "$O/x.vtu" --json --quality
new; refuse 2 "--json at the end without value" "json needs a value" "${M[@]}" -o "$O/x.vtu" --json
new; refuse 2 "--edge-size given twice" "edge-size given twice" "${M[@]}" -o "$O/x.vtu" --edge-size 1 --edge-size 2
new; refuse 2 "misspelt option" "unknown option '--qualty' \(did you mean --quality\?\)" "${M[@]}" -o "$O/x.vtu" --qualty
new; refuse 2 "single-dash option" "unknown option '-quality' \(did you mean --quality\?\)" "${M[@]}" -o "$O/x.vtu" -quality
new; refuse 2 "flag with a value" "quality takes no value" "${M[@]}" -o "$O/x.vtu" --quality=1
new; refuse 2 "no -o" "-o OUT is required" "${M[@]}"
new; refuse 2 "two inputs" "expected 1 argument, got 2" "${M[@]}" "$CUBE" -o "$O/x.vtu"
new; refuse 2 "input .xyz" "cube\.xyz: unknown format '\.xyz'" "$TTHEX" mesh "$WORK/cube.xyz" -o "$O/x.vtu"
new; refuse 1 "missing input" "nosuch\.off: no such file" "$TTHEX" mesh "$WORK/nosuch.off" -o "$O/x.vtu"
new; refuse 1 "input is a folder" "folder\.off: is a folder" "$TTHEX" mesh "$WORK/folder.off" -o "$O/x.vtu"
new; refuse 1 "-o is a folder" "folder\.vtu: is a folder" "${M[@]}" -o "$WORK/folder.vtu"
# the issue's case: this meshed everything, then failed and left x.vtu
new; refuse 1 "--json into a missing folder, before any work" "nodir/s\.json: folder .*nodir does not exist \(--json\)" \
  "${M[@]}" -o "$O/x.vtu" --json "$O/nodir/s.json"
new; refuse 1 "--json into a missing folder, before the (open) surface is read" "nodir" \
  "$TTHEX" mesh "$OPEN" -o "$O/x.vtu" --json "$O/nodir/s.json"
new; refuse 1 "--tets into a missing folder, before TetGen" "nodir/t\.vtu: folder .*does not exist \(--tets\)" \
  "${M[@]}" -o "$O/x.vtu" --tets "$O/nodir/t.vtu"
new; refuse 1 "-o into a missing folder" "nodir/x\.vtu: folder" "${M[@]}" -o "$O/nodir/x.vtu"
new; "${M[@]}" -o "$O/x.tth" --tets "$O/t.vtu" --json "$O/s.json" >/dev/null
check "mesh: exit 0 writes the mesh, the tets and the summary" [ -s "$O/x.tth" -a -s "$O/t.vtu" -a -s "$O/s.json" ]
check "mesh: nothing else" [ "$(ls "$O" | wc -l)" -eq 3 ]
# a failure after the tets are written: the main output cannot be (a file
# size limit its hexes exceed, the signal ignored so the write fails)
# (ASCII: the binary files are too small to tell apart by a KiB limit)
new; "${M[@]}" -o "$O/big.vtu" --tets "$O/t.vtu" --ascii >/dev/null
tets_kb=$(( $(stat -c %s "$O/t.vtu") / 1024 + 1 )) hex_kb=$(( $(stat -c %s "$O/big.vtu") / 1024 ))
check "mesh: the hexes' file is larger than the tets' ($tets_kb KiB < $hex_kb KiB)" [ "$tets_kb" -lt "$hex_kb" ]
new; expect_exit 1 "mesh: the main output fails after --tets was written" "" "x\.vtu: write failed" -- \
  bash -c "trap '' XFSZ; ulimit -f $tets_kb; exec '$TTHEX' mesh '$CUBE' --keep-surface -o '$O/x.vtu' --tets '$O/t.vtu' --json '$O/s.json' --ascii"
check "mesh: --tets and --json not left behind either" empty "$O"
new; echo keep > "$O/x.vtu"
expect_exit 1 "mesh: a failed run over an existing output" "" "write failed" -- \
  bash -c "trap '' XFSZ; ulimit -f $tets_kb; exec '$TTHEX' mesh '$CUBE' --keep-surface -o '$O/x.vtu' --tets '$O/t.vtu' --ascii"
check "mesh: the existing output is kept as it was, nothing else left" [ "$(cat "$O/x.vtu")" = keep -a "$(ls "$O")" = x.vtu ]

echo "# dice"
new; refuse 2 "--centroid incentre" "centroid: expected volume or shape, got 'incentre'" "$TTHEX" dice "$TETS" -o "$O/x.tth" --centroid incentre
new; refuse 2 "--smooth is not a dice option" "unknown option '--smooth'" "$TTHEX" dice "$TETS" -o "$O/x.tth" --smooth opt
new; refuse 1 "--json into a missing folder, before the (garbage) input is read" "nodir" \
  "$TTHEX" dice "$GARBAGE" -o "$O/x.tth" --json "$O/nodir/d.json"
new; refuse 2 "a surface is not a tet mesh" "cube\.off: unknown format '\.off'" "$TTHEX" dice "$CUBE" -o "$O/x.tth"
new; refuse 2 "smooth takes hex meshes" "unknown format '\.off'" "$TTHEX" smooth "$CUBE" -o "$O/x.tth"
new; refuse 1 "a tet deck is no hex mesh (.inp reads hex decks back)" "holds tets, a hex mesh was expected" \
  "$TTHEX" smooth "$DATA/box_static.inp" -o "$O/x.tth"

echo "# smooth"
S=("$TTHEX" smooth "$HEX")
new; refuse 2 "--iterations 1.5" "iterations: not a whole number" "${S[@]}" -o "$O/x.tth" --iterations 1.5
new; refuse 2 "--iterations 3,4" "iterations: not a whole number" "${S[@]}" -o "$O/x.tth" --iterations 3,4
new; refuse 2 "--weight with --method opt" "weight.*iso or thesis only" "${S[@]}" -o "$O/x.tth" --weight 0.5
new; refuse 2 "--polish with --method iso" "polish is a step of --method opt only" "${S[@]}" -o "$O/x.tth" --method iso --polish 5
new; refuse 2 "--joint-target nan" "joint-target: not a finite number" "${S[@]}" -o "$O/x.tth" --joint-target nan
new; refuse 2 "--threads -1" "threads: must be in \[0, 1024\]" "${S[@]}" -o "$O/x.tth" --threads -1
new; refuse 1 "--json into a missing folder, before the (garbage) input is read" "nodir" \
  "$TTHEX" smooth "$GARBAGE" -o "$O/x.tth" --json "$O/nodir/s.json"
new; "${S[@]}" -o "$O/x.tth" --method iso --weight 0.5 --iterations 2 >/dev/null
check "smooth: exit 0 with --method iso --weight 0.5" [ -s "$O/x.tth" ]

echo "# quality"
new; refuse 2 "--threads x" "threads: not a whole number" "$TTHEX" quality "$HEX" --threads x
new; refuse 2 "--cells .txt" "c\.txt: unknown format '\.txt' \(--cells\) \(use \.csv\)" "$TTHEX" quality "$HEX" --cells "$O/c.txt"
new; refuse 2 "--plot .png" "unknown format '\.png' \(--plot\)" "$TTHEX" quality "$HEX" --plot "$O/p.png"
new; refuse 2 "--cells and --json the same file" "named by both" "$TTHEX" quality "$HEX" --cells "$O/a.csv" --json "$O/a.csv"
new; refuse 1 "--cells into a missing folder, before the (garbage) input is read" "nodir/c\.csv: folder .*\(--cells\)" \
  "$TTHEX" quality "$GARBAGE" --cells "$O/nodir/c.csv"
new; refuse 1 "--plot into a missing folder" "nodir/p\.svg" "$TTHEX" quality "$HEX" --cells "$O/c.csv" --plot "$O/nodir/p.svg"
new; "$TTHEX" quality "$HEX" --cells "$O/c.csv" --plot "$O/p.svg" --json "$O/q.json" >/dev/null
check "quality: exit 0 writes the three files" [ "$(ls "$O" | wc -l)" -eq 3 ]

echo "# coarsen"
C=("$TTHEX" coarsen "$PLATE")
new; refuse 2 "no selection" "give at least one of --node, --nodes, --region, --all" "${C[@]}" -o "$O/x.tth"
new; refuse 2 "--all with --node" "all and --node cannot be combined" "${C[@]}" -o "$O/x.tth" --all --node 5
new; refuse 2 "--node 0" "node: must be >= 1, got '0'" "${C[@]}" -o "$O/x.tth" --node 0
new; refuse 2 "--node 3x" "node: not a whole number: '3x'" "${C[@]}" -o "$O/x.tth" --node 3x
new; refuse 2 "--passes 0" "passes: must be in \[1, 1000\]" "${C[@]}" -o "$O/x.tth" --all --passes 0
new; refuse 2 "--min-quality 1" "min-quality: must be in \[0, 1\)" "${C[@]}" -o "$O/x.tth" --all --min-quality 1
new; refuse 2 "--region box with 3 numbers, before the (garbage) input is read" "region box: needs 6" \
  "$TTHEX" coarsen "$GARBAGE" -o "$O/x.tth" --region box:1,2,3
new; refuse 2 "--region sphere radius 0" "radius must be > 0" "${C[@]}" -o "$O/x.tth" --region sphere:1,1,0,0
new; refuse 2 "--region box with nan" "not a finite number: 'nan'" "${C[@]}" -o "$O/x.tth" --region box:0,0,0,1,1,nan
new; refuse 2 "--region cone" "expected box:.*or sphere:" "${C[@]}" -o "$O/x.tth" --region cone:1,2
new; refuse 1 "--region with no node inside" "region box:100,100,100,101,101,101: no node of .*plate\.tth is inside \(its nodes span \(0, 0, 0\) - \(6, 10, 1\)\)" \
  "${C[@]}" -o "$O/x.tth" --region box:100,100,100,101,101,101 --json "$O/c.json" --log "$O/c.jsonl"
new; refuse 1 "one of two regions with no node inside" "sphere:50,50,50,1: no node" \
  "${C[@]}" -o "$O/x.tth" --region sphere:3,5,0,2 --region sphere:50,50,50,1
printf '# nothing\n' > "$WORK/none.nodes"
new; refuse 1 "--nodes file listing no node" "none\.nodes: lists no node" "${C[@]}" -o "$O/x.tth" --nodes "$WORK/none.nodes"
new; refuse 1 "--nodes file missing" "nosuch\.nodes: no such file \(--nodes\)" "${C[@]}" -o "$O/x.tth" --nodes "$WORK/nosuch.nodes"
new; refuse 1 "--log into a missing folder" "nodir/c\.jsonl: folder .*\(--log\)" "${C[@]}" -o "$O/x.tth" --all --log "$O/nodir/c.jsonl"
new; refuse 1 "--node beyond the mesh" "node 999 does not exist \(the mesh has 154 nodes\)" "${C[@]}" -o "$O/x.tth" --node 999 --log "$O/c.jsonl"

echo "# generate"
new; refuse 2 "plate --n (the plate is fixed)" "n does not apply to plate \(only to box or cylinder\)" "$TTHEX" generate plate --n 3,3,3 -o "$O/p.tth"
new; refuse 2 "plate --size" "size does not apply to plate" "$TTHEX" generate plate --size 1,1,1 -o "$O/p.tth"
new; refuse 2 "box --n 3,3,3junk" "n: not a whole number: '3junk'" "$TTHEX" generate box --n 3,3,3junk -o "$O/b.tth"
new; refuse 2 "box --size 1,1,1e" "size: not a finite number: '1e'" "$TTHEX" generate box --n 3,3,3 --size 1,1,1e -o "$O/b.tth"
new; refuse 2 "box --n 3,3" "box takes NX,NY,NZ" "$TTHEX" generate box --n 3,3 -o "$O/b.tth"
new; refuse 2 "box --size 1,1" "size: expected 3 comma-separated numbers" "$TTHEX" generate box --size 1,1 -o "$O/b.tth"
new; refuse 2 "box --n 0,3,3" "n: must be in \[1, 10000\], got '0'" "$TTHEX" generate box --n 0,3,3 -o "$O/b.tth"
new; refuse 2 "box --radius" "radius does not apply to box \(only to cylinder\)" "$TTHEX" generate box --radius 2 -o "$O/b.tth"
new; refuse 2 "cylinder --n 3,3,3" "cylinder takes one count N" "$TTHEX" generate cylinder --n 3,3,3 -o "$O/c.tth"
new; refuse 2 "cylinder --grading 0" "grading: must be > 0" "$TTHEX" generate cylinder --grading 0 -o "$O/c.tth"
new; refuse 2 "kind sphere" "KIND: expected box, plate or cylinder, got 'sphere'" "$TTHEX" generate sphere -o "$O/s.tth"
new; refuse 1 "-o into a missing folder" "nodir" "$TTHEX" generate box -o "$O/nodir/b.tth"
new; "$TTHEX" generate box --n 3,2,1 --size 6,4,2 -o "$O/b.tth" >/dev/null
"$TTHEX" info "$O/b.tth" --json "$WORK/b.json" >/dev/null
check "generate box --n 3,2,1 --size 6,4,2: 6 hexes of volume 48" /usr/bin/python3 -c "
import json; j=json.load(open('$WORK/b.json')); assert j['hexes']==6 and abs(j['volume']-48)<1e-12, j"
new; "$TTHEX" generate cylinder --n 4 --rings 2 --layers 3 -o "$O/c.tth" >/dev/null
"$TTHEX" info "$O/c.tth" --json "$WORK/c.json" >/dev/null
check "generate cylinder --n 4 --rings 2 --layers 3: (16 + 4*4*2) * 3 = 144 hexes" [ "$(json_get "$WORK/c.json" hexes)" -eq 144 ]

echo "# export"
E=("$TTHEX" export "$BOX")
new; refuse 2 "--young -5" "young: must be > 0, got '-5'" "${E[@]}" -o "$O/x.inp" --young -5
new; refuse 2 "--young 0" "young: must be > 0" "${E[@]}" -o "$O/x.inp" --young 0
new; refuse 2 "--poisson 0.5" "poisson: must be in \(-1, 0.5\)" "${E[@]}" -o "$O/x.inp" --poisson 0.5
new; refuse 2 "--transition exacct" "transition: expected constraints or exact" "${E[@]}" -o "$O/x.inp" --transition exacct
new; refuse 2 "-o .vtu is not a deck" "x\.vtu: unknown format '\.vtu'" "${E[@]}" -o "$O/x.vtu"
new; refuse 2 "--young with .mesh" "young applies to .inp and .k decks only" "${E[@]}" -o "$O/x.mesh" --young 1000
new; refuse 1 "--json into a missing folder, before the (garbage) input is read" "nodir" \
  "$TTHEX" export "$GARBAGE" -o "$O/x.inp" --json "$O/nodir/e.json"
new; "${E[@]}" -o "$O/x.inp" --young 1000 --poisson 0.25 >/dev/null
check "export: --young 1000 --poisson 0.25 written" grep -q "^1000\., 0\.25$" "$O/x.inp"

echo "# verify"
V=("$TTHEX" verify "$BOX")
new; refuse 2 "--tol -1" "tol: must be in \(0, 1\), got '-1'" "${V[@]}" --tol -1 --json "$O/v.json"
new; refuse 2 "--tol 0" "tol: must be in \(0, 1\)" "${V[@]}" --tol 0
new; refuse 2 "--tol nan" "tol: not a finite number" "${V[@]}" --tol nan
new; refuse 2 "--solver lu" "solver: expected auto, direct or cg" "${V[@]}" --solver lu
new; refuse 2 "--heat-only with --elasticity-only" "heat-only and --elasticity-only" "${V[@]}" --heat-only --elasticity-only
new; refuse 2 "--poisson with --heat-only" "poisson is for the elasticity test" "${V[@]}" --heat-only --poisson 0.2
new; refuse 1 "--json into a missing folder, before the (garbage) input is read" "nodir" \
  "$TTHEX" verify "$GARBAGE" --json "$O/nodir/v.json"
new; refuse 1 "the plate (one element thick): nothing to solve, points to --free-z" \
  "every node is fixed.*a plate one element thick\? --free-z frees its \+-z faces" "$TTHEX" verify "$PLATE" --json "$O/v.json"
new; refuse 1 "one hex with --free-z: nothing to solve, no --free-z advice" "even with --free-z" \
  "$TTHEX" verify "$WORK/one.tth" --free-z
check "the plate with --free-z passes (exit 0)" bash -c "'$TTHEX' verify '$PLATE' --free-z | grep -q 'patch test PASSED'"
new; rc=0; "${V[@]}" --tol 1e-300 --json "$O/v.json" >/dev/null || rc=$?
check "verify: a failed patch test exits 3 (rc $rc)" [ "$rc" -eq 3 ]
check "verify: ... and writes its JSON with passed false" [ "$(json_get "$O/v.json" passed)" = False ]

echo "# convert"
new; refuse 2 "one argument" "expected 2 arguments, got 1" "$TTHEX" convert "$HEX"
new; refuse 2 "OUT .inp points to tthex export" "x\.inp: unknown format '\.inp'.*tthex export" "$TTHEX" convert "$HEX" "$O/x.inp"
new; refuse 2 "--json takes no value" "json takes no value" "$TTHEX" convert "$HEX" "$O/x.vtu" --json=x
new; refuse 1 "tets into .tth" "holds tets; \.tth holds hex meshes only" "$TTHEX" convert "$TETS" "$O/x.tth"
new; refuse 1 "OUT into a missing folder, before the (garbage) input is read" "nodir" "$TTHEX" convert "$GARBAGE" "$O/nodir/x.vtu"

echo "# info"
new; refuse 2 "two files" "expected 1 argument, got 2" "$TTHEX" info "$HEX" "$HEX"
new; refuse 2 "--json .json given twice" "json given twice" "$TTHEX" info "$HEX" --json "$O/a.json" --json "$O/b.json"
new; refuse 1 "--json into a missing folder, before the (garbage) input is read" "nodir" \
  "$TTHEX" info "$GARBAGE" --json "$O/nodir/i.json"
new; refuse 1 "missing file" "nosuch\.vtu: no such file" "$TTHEX" info "$WORK/nosuch.vtu"
finish
