#!/usr/bin/env bash
# Accuracy study (issue 7; thesis future work 5): is coarsening worth it?
# A cantilever 10 x 1 x 1 (E = 210000, nu = 0, clamped at x = 0, tip load
# P = 1 in -z spread over the tip nodes) on a fine hex mesh and on coarsened
# versions of it (tthex coarsen; the tip half only, or everywhere), exported
# with both transition exports and solved by CalculiX. Error = relative error
# of the mean tip deflection against Timoshenko beam theory,
# PL^3/(3EI) + PL/(kGA), k = 5/6.
# usage: bench/accuracy_study.sh [TTHEX] [NX]      (default NX = 80: 80x8x8)
set -euo pipefail
TTHEX=${1:-${TTHEX:-tthex}}
NX=${2:-80}
N=$((NX / 10))
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
"$TTHEX" generate box -o fine.tth --n "$NX,$N,$N" --size 10,1,1 >/dev/null
"$TTHEX" generate box -o half.tth --n "$((NX / 2)),$((N / 2)),$((N / 2))" --size 10,1,1 >/dev/null
"$TTHEX" coarsen fine.tth -o tip.tth --region box:5,-1,-1,11,2,2 >/dev/null
"$TTHEX" coarsen fine.tth -o tip3.tth --region box:5,-1,-1,11,2,2 --passes 3 >/dev/null
"$TTHEX" coarsen fine.tth -o all1.tth --all >/dev/null
"$TTHEX" coarsen fine.tth -o all3.tth --all --passes 3 >/dev/null
/usr/bin/python3 - "$TTHEX" <<'PY'
import os, re, subprocess, sys, time
tthex = sys.argv[1]
E, P, L, b, h = 210000.0, 1.0, 10.0, 1.0, 1.0
I, A, G = b * h**3 / 12, b * h, E / 2
exact = P * L**3 / (3 * E * I) + P * L / (5 / 6 * G * A)
def deck_nodes(path):
    nodes, sets, cur = {}, {}, None
    for line in open(path):
        s = line.strip()
        if not s or s.startswith("**"): continue
        if s.startswith("*"):
            k = s.upper(); cur = None
            if k.startswith("*NODE") and "PRINT" not in k: cur = "N"
            elif k.startswith("*NSET"):
                cur = re.search(r"NSET=(\w+)", k).group(1); sets[cur] = []
            continue
        f = [t for t in s.split(",") if t.strip()]
        if cur == "N": nodes[int(f[0])] = tuple(map(float, f[1:4]))
        elif cur: sets[cur] += [int(t) for t in f]
    return nodes, sets
rows = []
for name, mesh in [("fine", "fine.tth"), ("uniform, half the resolution", "half.tth"),
                   ("coarsened tip half, 1 pass", "tip.tth"), ("coarsened tip half, 3 passes", "tip3.tth"),
                   ("coarsened everywhere, 1 pass", "all1.tth"), ("coarsened everywhere, 3 passes", "all3.tth")]:
    for mode in ("constraints", "exact"):
        if name.startswith(("fine", "uniform")) and mode == "exact": continue
        job = f"{os.path.splitext(mesh)[0]}_{mode}"
        hexes = int(re.search(r"HEXES (\d+)", open(mesh).read()).group(1))
        ex = subprocess.run([tthex, "export", mesh, "-o", job + ".inp", "--transition", mode, "--poisson", "0"],
                            capture_output=True, text=True)
        if ex.returncode != 0:   # the writers refuse non-conforming grading
            n = re.search(r"(\d+) broken 2:1 grading", ex.stderr)
            rows.append((name, mode, hexes, "-", "-", None, None, None,
                         f"export refused: {n.group(1) if n else '?'} non-conforming graded faces"))
            continue
        nodes, sets = deck_nodes(job + ".inp")
        bnd = sets["BOUNDARY"]
        clamp = [n for n in bnd if nodes[n][0] < 1e-9]
        tip = [n for n in bnd if nodes[n][0] > L - 1e-9]
        with open(job + ".inp", "a") as f:
            f.write("*STEP\n*STATIC\n*BOUNDARY\n")
            for n in clamp: f.write(f"{n}, 1, 3, 0.\n")
            f.write("*CLOAD\n")
            for n in tip: f.write(f"{n}, 3, {-P / len(tip):.13e}\n")
            f.write("*NODE PRINT, NSET=NALL\nU\n*END STEP\n")
        t0 = time.time()
        r = subprocess.run(["ccx", job], capture_output=True, text=True)
        dt = time.time() - t0
        if r.returncode != 0: sys.exit(f"ccx {job} failed: {r.stdout[-500:]}")
        u = {}
        for line in open(job + ".dat"):
            t = line.split()
            if len(t) == 4:
                try: u[int(t[0])] = float(t[3])
                except ValueError: pass
        tipn = [n for n in nodes if nodes[n][0] > L - 1e-9]
        d = -sum(u[n] for n in tipn) / len(tipn)
        c3d8 = int(re.search(r"(\d+) C3D8", open(job + ".inp").read()).group(1))
        rows.append((name, mode, hexes, c3d8, len(nodes), d, abs(d - exact) / exact, dt, ""))
print(f"cantilever 10x1x1, E={E:g}, nu=0, P={P:g}: Timoshenko tip deflection {exact:.6e}")
print(f"| mesh | export | hexes | C3D8 in deck | nodes | tip deflection | error vs beam theory | ccx time (s) |")
print(f"|---|---|---|---|---|---|---|---|")
for r in rows:
    if r[5] is None:
        print(f"| {r[0]} | {r[1]} | {r[2]} | - | - | {r[8]} | | |")
    else:
        print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} | {r[5]:.6e} | {100 * r[6]:.2f} % | {r[7]:.2f} |")
PY
