#!/usr/bin/python3
"""CalculiX proof that tthex's graded meshes are valid FE meshes (issue 7).

For coarsened samples (the thesis's plate, 60 -> 36 hexes, diced and
coarsened cubes, with and without the shift of the hanging nodes) and both
transition exports (constraints, exact):
  tthex export -> .inp, append a step with a linear displacement on the
  BOUNDARY node set, run ccx, read the .dat: every node must reproduce the
  field to 1e-6 of the largest displacement (ccx prints 7 digits) and the
  stress must be the field's at every integration point. The same deck with
  its equations left out (--no-equations) must FAIL, so the test can fail.
tthex verify must agree (<= 1e-9).
Needs Debian calculix-ccx (skipped with exit 77... reported as failure if
absent, since the issue requires it).
"""
import os, re, shutil, subprocess, sys, tempfile

TTHEX = os.environ.get("TTHEX", "tthex")
SRC = os.environ.get("TTHEX_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
CCX = shutil.which("ccx") or shutil.which("ccx_2.20")
E, NU = 210000.0, 0.3
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print("ok  ", name, detail)
    else:
        failed += 1
        print("FAIL", name, detail)


def run(*cmd, cwd=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: rc {r.returncode}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return r.stdout


def read_deck(path):
    """nodes {label: (x,y,z)} and node sets {name: [labels]} of our .inp."""
    nodes, sets, cur = {}, {}, None
    for line in open(path):
        s = line.strip()
        if not s or s.startswith("**"):
            continue
        if s.startswith("*"):
            kw = s.upper()
            cur = None
            if kw.startswith("*NODE") and "PRINT" not in kw:
                cur = ("node", None)
            elif kw.startswith("*NSET"):
                name = re.search(r"NSET=([A-Z0-9_]+)", kw).group(1)
                sets[name] = []
                cur = ("nset", name)
            continue
        if cur is None:
            continue
        f = [t for t in s.split(",") if t.strip()]
        if cur[0] == "node":
            nodes[int(f[0])] = tuple(float(t) for t in f[1:4])
        else:
            sets[cur[1]] += [int(t) for t in f]
    return nodes, sets


def field(plane_stress):
    """u = u0 + G x (physical units); returns (u0, G, sigma)."""
    if plane_stress:   # sigma_zz = 0, no shear with z: +-z faces traction free
        exx, eyy, exy, w = 1.0e-3, -0.7e-3, 0.4e-3, 0.2e-3
        ezz = -NU / (1 - NU) * (exx + eyy)
        G = [[exx, exy - w, 0], [exy + w, eyy, 0], [0, 0, ezz]]
    else:
        G = [[1.0e-3, 0.3e-3, -0.2e-3], [0.5e-3, -0.7e-3, 0.4e-3], [-0.3e-3, 0.2e-3, 0.6e-3]]
    u0 = [1e-4, -2e-4, 3e-4]
    eps = [[0.5 * (G[i][j] + G[j][i]) for j in range(3)] for i in range(3)]
    lam, mu = E * NU / ((1 + NU) * (1 - 2 * NU)), E / (2 * (1 + NU))
    tr = eps[0][0] + eps[1][1] + eps[2][2]
    sig = [[lam * tr * (i == j) + 2 * mu * eps[i][j] for j in range(3)] for i in range(3)]
    return u0, G, sig


def disp(u0, G, x):
    return [u0[i] + sum(G[i][j] * x[j] for j in range(3)) for i in range(3)]


def patch(deck, plane_stress):
    """Appends the step, runs ccx; returns (rel nodal error, rel stress error)."""
    nodes, sets = read_deck(deck)
    fixed = sets["BOUNDARY"]
    if plane_stress:   # only the rim: nodes on the x/y sides of the plate
        xs = [p[0] for p in nodes.values()]; ys = [p[1] for p in nodes.values()]
        lo = (min(xs), min(ys)); hi = (max(xs), max(ys))
        tol = 1e-9 * max(hi[0] - lo[0], hi[1] - lo[1])
        fixed = [n for n in fixed if abs(nodes[n][0] - lo[0]) < tol or abs(nodes[n][0] - hi[0]) < tol
                 or abs(nodes[n][1] - lo[1]) < tol or abs(nodes[n][1] - hi[1]) < tol]
    u0, G, sig = field(plane_stress)
    with open(deck, "a") as f:
        f.write("*STEP\n*STATIC\n*BOUNDARY\n")
        for n in fixed:
            u = disp(u0, G, nodes[n])
            for d in range(3):
                f.write(f"{n}, {d + 1}, {d + 1}, {u[d]:.13e}\n")
        f.write("*NODE PRINT, NSET=NALL\nU\n*EL PRINT, ELSET=EALL\nS\n*END STEP\n")
    job = os.path.splitext(os.path.basename(deck))[0]
    r = subprocess.run([CCX, job], cwd=os.path.dirname(deck), capture_output=True, text=True)
    if r.returncode != 0 or "*ERROR" in r.stdout:
        raise RuntimeError(f"ccx {job}: rc {r.returncode}: " +
                           "; ".join(l for l in r.stdout.splitlines() if "ERROR" in l)[:800])
    dat = open(os.path.join(os.path.dirname(deck), job + ".dat")).read().splitlines()
    mode, err, umax, serr = None, 0.0, 0.0, 0.0
    smax = max(abs(sig[i][j]) for i in range(3) for j in range(3))
    order = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
    nu_lines = ns_lines = 0
    for line in dat:
        if "displacements" in line:
            mode = "u"; continue
        if "stresses" in line:
            mode = "s"; continue
        t = line.split()
        if not t:
            continue
        try:
            v = [float(x) for x in t]
        except ValueError:
            mode = None; continue
        if mode == "u" and len(v) == 4:
            n = int(v[0]); ex = disp(u0, G, nodes[n])
            err = max(err, max(abs(v[1 + d] - ex[d]) for d in range(3)))
            umax = max(umax, max(abs(e) for e in ex)); nu_lines += 1
        elif mode == "s" and len(v) == 8:
            serr = max(serr, max(abs(v[2 + k] - sig[i][j]) for k, (i, j) in enumerate(order)))
            ns_lines += 1
    if nu_lines != len(nodes) or ns_lines == 0:
        raise RuntimeError(f"{job}.dat: {nu_lines} displacement lines for {len(nodes)} nodes, {ns_lines} stress lines")
    return err / umax, serr / smax, len(fixed), len(nodes)


def main():
    if not CCX:
        print("FAIL calculix-ccx is not installed (apt-get install calculix-ccx)")
        return 1
    work = tempfile.mkdtemp(prefix="ccx_patch_")
    try:
        samples = []
        plate = os.path.join(work, "plate.tth")
        run(TTHEX, "generate", "plate", "-o", plate)
        with open(os.path.join(work, "plate.nodes"), "w") as f:   # the thesis's 24 steps
            for x in (2, 4):
                for y in range(1, 9):
                    f.write(f"{(11 + y + 1) * 7 + x + 1}\n")
            for x in (1, 5):
                for y in (2, 4, 6, 8):
                    f.write(f"{(11 + y) * 7 + x + 1}\n")
        run(TTHEX, "coarsen", plate, "-o", os.path.join(work, "plate_c.tth"),
            "--nodes", os.path.join(work, "plate.nodes"), "--n", "2")
        samples.append(("plate", os.path.join(work, "plate_c.tth"), True))
        run(TTHEX, "coarsen", plate, "-o", os.path.join(work, "plate_all.tth"), "--all")
        samples.append(("plate --all", os.path.join(work, "plate_all.tth"), True))
        cube = os.path.join(work, "cube.tth")
        run(TTHEX, "mesh", os.path.join(SRC, "data", "cube.off"), "-o", cube, "--edge-size", "0.7")
        run(TTHEX, "coarsen", cube, "-o", os.path.join(work, "cube_c.tth"), "--all")
        samples.append(("diced cube --all", os.path.join(work, "cube_c.tth"), False))
        # --no-shift: the hanging nodes stay where dicing put them, off their
        # parents' midpoints. Tied to the midpoints by equations they would
        # not reproduce a linear field (12 % off when that deck was written),
        # so the constraints export refuses it; the exact export must pass.
        cube5 = os.path.join(work, "cube5.tth")
        run(TTHEX, "mesh", os.path.join(SRC, "data", "cube.off"), "-o", cube5, "--edge-size", "0.5")
        noshift = os.path.join(work, "cube5_ns.tth")
        run(TTHEX, "coarsen", cube5, "-o", noshift, "--all", "--passes", "3", "--no-shift")
        samples.append(("diced cube --all --no-shift", noshift, False, ("exact",)))
        deck = os.path.join(work, "noshift_constraints.inp")
        r = subprocess.run([TTHEX, "export", noshift, "-o", deck], capture_output=True, text=True)
        check("--no-shift mesh: the constraints export refuses it, no file",
              r.returncode == 1 and "use --transition exact" in r.stderr and not os.path.exists(deck),
              f"(rc {r.returncode}: {r.stderr.strip()[-160:]})")
        cross = os.path.join(work, "cross.tth")   # a diced CAD-like part (24k hexes)
        run(TTHEX, "mesh", os.path.join(SRC, "data", "cross.off"), "-o", cross, "--edge-size", "0.08")
        run(TTHEX, "coarsen", cross, "-o", os.path.join(work, "cross_c.tth"), "--all")
        samples.append(("diced cross --all", os.path.join(work, "cross_c.tth"), False))
        cyl = os.path.join(work, "cyl.tth")
        run(TTHEX, "generate", "cylinder", "-o", cyl)
        run(TTHEX, "coarsen", cyl, "-o", os.path.join(work, "cyl_c.tth"), "--all", "--passes", "2")
        samples.append(("graded cylinder --all", os.path.join(work, "cyl_c.tth"), False))
        box = os.path.join(work, "box.tth")
        run(TTHEX, "generate", "box", "--n", "40,4,4", "-o", box)
        run(TTHEX, "coarsen", box, "-o", os.path.join(work, "box_c.tth"), "--all", "--passes", "3")
        samples.append(("40x4x4 box --all", os.path.join(work, "box_c.tth"), False))
        # the Exodus II file opens in VTK with every hex
        exo = os.path.join(work, "cyl_c.exo")
        info = run(TTHEX, "export", os.path.join(work, "cyl_c.tth"), "-o", exo)
        try:
            import vtk
            r = vtk.vtkExodusIIReader()
            r.SetFileName(exo)
            r.UpdateInformation()
            r.SetAllArrayStatus(vtk.vtkExodusIIReader.ELEM_BLOCK, 1)
            r.Update()
            it = r.GetOutput().NewIterator()
            it.InitTraversal()
            cells = 0
            while not it.IsDoneWithTraversal():
                cells += it.GetCurrentDataObject().GetNumberOfCells()
                it.GoToNextItem()
            n = int(re.search(r"(\d+) hexes", info).group(1))
            check("Exodus II file opens in VTK with every hex", cells == n, f"({cells} of {n})")
        except ImportError:
            check("Exodus II file opens in VTK (python3-vtk9)", False, "(no vtk module)")
        for name, mesh, ps, *modes in samples:
            out = run(TTHEX, "verify", mesh, *(["--free-z"] if ps else []))
            rel = max(float(x) for x in re.findall(r"= ([0-9.e+-]+) relative", out))
            check(f"{name}: tthex verify <= 1e-9", rel <= 1e-9 and "PASSED" in out, f"({rel:.2e})")
            for mode in (modes[0] if modes else ("constraints", "exact")):
                deck = os.path.join(work, f"{re.sub('[^a-z]', '_', name)}_{mode}.inp")
                info = run(TTHEX, "export", mesh, "-o", deck, "--transition", mode)
                eu, es, nfix, nn = patch(deck, ps)
                check(f"{name} [{mode}]: ccx nodal error <= 1e-6", eu <= 1e-6,
                      f"({eu:.2e}, {nn} nodes, {nfix} fixed)")
                check(f"{name} [{mode}]: ccx stress uniform", es <= 1e-5, f"({es:.2e})")
                bad = deck.replace(".inp", "_noeq.inp")
                run(TTHEX, "export", mesh, "-o", bad, "--transition", mode, "--no-equations")
                try:
                    bu, bs, _, _ = patch(bad, ps)
                    check(f"{name} [{mode}]: without equations the patch test fails", bu > 1e-4,
                          f"({bu:.2e} nodal, {bs:.2e} stress)")
                except RuntimeError as e:   # ccx refusing it is a failure too
                    check(f"{name} [{mode}]: without equations the patch test fails", True, f"(ccx: {e})")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
