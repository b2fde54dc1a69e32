#!/usr/bin/python3
"""Accuracy study (issue 17): does grading pay in a real analysis?

Two CalculiX analyses with a closed-form or handbook reference (not another
mesh), each meshed four ways: tthex uniform at several sizes, tthex graded
tets (--size near:), tthex graded + coarsening (--grade, both transition
exports), and gmsh 4.8 with the same size field and all-hex subdivision
(Mesh.SubdivisionAlgorithm 2, SecondOrderLinear 1) as the peer.

1. plate: finite-width plate with a central circular hole under uniaxial
   tension, d/W = 0.25, t/d = 0.2, L/W = 2; an eighth model (symmetry planes
   x = 0, y = 0 and the mid-plane z = 0), uniform traction on the far end.
   Measured: the net-section Kt from the thickness mean of the nodal
   averaged axial stress (CalculiX .frd, C3D8) along the hole's root line
   (x = r, y = 0). Reference: Peterson's (Pilkey & Pilkey, Peterson's Stress
   Concentration Factors, 3rd ed., chart 4.1, as the polynomial
   Kt_n = 2 + 0.284(1 - d/W) - 0.600(1 - d/W)^2 + 1.32(1 - d/W)^3) = 2.432 at
   d/W = 0.25 (Heywood's 2 + (1 - d/W)^3 gives 2.422). Peterson's factor is a
   plane-stress one; for a plate with traction-free faces the thickness mean
   of the 3D stresses obeys the plane-stress equations (generalized plane
   stress), so the thickness mean is what compares with it.
2. cylinder: thick-walled cylinder a = 1, b = 2 under internal pressure p, a
   quarter model (symmetry planes x = 0 and y = 0) one slice of height T with
   u_z = 0 on both faces: plane strain. Reference: Lame, hoop stress at the
   bore p (b^2 + a^2) / (b^2 - a^2) and radial displacement
   (1 + nu) p a^3 / (E (b^2 - a^2)) ((1 - 2 nu) + b^2 / a^2). Measured: their
   means over the bore's nodes.

usage: bench/accuracy.py TTHEX WORKDIR OUT_JSON [--quick]
"""
import json
import math
import os
import re
import subprocess
import sys
import time

import gmsh
import numpy as np

E, NU = 210000.0, 0.3
PLATE = dict(r=2.5, W=20.0, L=40.0, t=1.0, s=100.0)  # s: gross traction
CYL = dict(a=1.0, b=2.0, T=0.5, p=100.0)
GRADING = 1.3
ENV = dict(os.environ, OMP_NUM_THREADS="1")


def kt_peterson(dw):
    q = 1 - dw
    return 2 + 0.284 * q - 0.600 * q ** 2 + 1.32 * q ** 3


# ---- geometry and gmsh meshes ------------------------------------------


def build(case):
    """The solid in gmsh's OCC kernel; returns the fine surface's tag."""
    gmsh.model.add(case)
    occ = gmsh.model.occ
    if case == "plate":
        P = PLATE
        box = occ.addBox(0, 0, 0, P["W"] / 2, P["L"] / 2, P["t"] / 2)
        hole = occ.addCylinder(0, 0, -1, 0, 0, P["t"] + 2, P["r"])
        occ.cut([(3, box)], [(3, hole)])
    else:
        C = CYL
        out = occ.addCylinder(0, 0, 0, 0, 0, C["T"], C["b"], angle=math.pi / 2)
        inn = occ.addCylinder(0, 0, 0, 0, 0, C["T"], C["a"], angle=math.pi / 2)
        occ.cut([(3, out)], [(3, inn)])
    occ.synchronize()
    cyl = [t for d, t in gmsh.model.getEntities(2)
           if gmsh.model.getType(2, t) == "Cylinder"]
    # the hole, or the bore: the cylindrical face of the smaller radius
    return min(cyl, key=lambda t: gmsh.model.getBoundingBox(2, t)[3])


def sizes(h_far, h_fine, fine_surface):
    """Uniform h_far, or h_fine at the surface growing by GRADING per
    element-length of distance (tthex's rule h + (G - 1) d, as a Threshold
    field that is linear between DistMin = 0 and DistMax)."""
    for o in ("MeshSizeFromPoints", "MeshSizeFromCurvature",
              "MeshSizeExtendFromBoundary"):
        gmsh.option.setNumber("Mesh." + o, 0)
    gmsh.option.setNumber("Mesh.MeshSizeMax", h_far)
    if h_fine is None:
        gmsh.option.setNumber("Mesh.MeshSizeMin", h_far)
        return
    gmsh.option.setNumber("Mesh.MeshSizeMin", h_fine)
    f = gmsh.model.mesh.field
    f.add("Distance", 1)
    f.setNumbers(1, "SurfacesList", [fine_surface])
    f.setNumber(1, "NumPointsPerCurve", 100)
    f.add("Threshold", 2)
    f.setNumber(2, "InField", 1)
    f.setNumber(2, "SizeMin", h_fine)
    f.setNumber(2, "SizeMax", h_far)
    f.setNumber(2, "DistMin", 0)
    f.setNumber(2, "DistMax", (h_far - h_fine) / (GRADING - 1))
    f.setAsBackgroundMesh(2)


def surface_files(case, h_far, h_fine, stl, patch_off):
    """The solid's surface (STL, for tthex) with the size field, and the
    fine surface's triangles (OFF, tthex's near: patch)."""
    gmsh.clear()
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 0)
    fine = build(case)
    sizes(h_far, h_fine, fine)
    gmsh.model.mesh.generate(2)
    gmsh.write(stl)
    if patch_off:
        tags, xyz, _ = gmsh.model.mesh.getNodes(2, fine, includeBoundary=True)
        idx = {int(t): i for i, t in enumerate(tags)}
        _, _, nodes = gmsh.model.mesh.getElements(2, fine)
        tri = np.array(nodes[0], dtype=int).reshape(-1, 3)
        pts = np.array(xyz).reshape(-1, 3)
        with open(patch_off, "w") as f:
            f.write(f"OFF\n{len(pts)} {len(tri)} 0\n")
            for p in pts:
                f.write(f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
            for t in tri:
                f.write(f"3 {idx[t[0]]} {idx[t[1]]} {idx[t[2]]}\n")


def gmsh_deck(case, h_far, h_fine, inp):
    """gmsh's graded all-hex mesh (tets subdivided into 4 hexes each) as a
    C3D8 deck; returns (hexes, nodes, seconds)."""
    gmsh.clear()
    fine = build(case)
    sizes(h_far, h_fine, fine)
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 2)
    gmsh.option.setNumber("Mesh.SecondOrderLinear", 1)
    t0 = time.time()
    gmsh.model.mesh.generate(3)
    dt = time.time() - t0
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    pts = np.array(xyz).reshape(-1, 3)
    _, enodes = gmsh.model.mesh.getElementsByType(5)  # 8-node hexes
    hexes = np.array(enodes, dtype=int).reshape(-1, 8)
    used = set(int(v) for v in np.unique(hexes))
    with open(inp, "w") as f:
        f.write("*NODE, NSET=NALL\n")
        for t, p in zip(tags, pts):
            if int(t) in used:
                f.write(f"{int(t)}, {p[0]:.12e}, {p[1]:.12e}, {p[2]:.12e}\n")
        f.write("*ELEMENT, TYPE=C3D8, ELSET=EALL\n")
        for i, h in enumerate(hexes):  # gmsh's hex order is Abaqus's
            f.write(f"{i + 1}, " + ", ".join(str(int(v)) for v in h) + "\n")
        f.write(f"*MATERIAL, NAME=M\n*ELASTIC\n{E:g}, {NU:g}\n"
                "*SOLID SECTION, ELSET=EALL, MATERIAL=M\n")
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 0)
    return len(hexes), len(used), dt


# ---- decks: read back, loads, CalculiX ---------------------------------

FACES = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5),
         (2, 3, 7, 6), (3, 0, 4, 7)]  # C3D8 faces S1-S6


def read_deck(path):
    """Nodes, C3D8 elements, the HANGING set (tthex's dependent nodes) and
    the BOUNDARY set (tthex's boundary nodes; None in gmsh's decks)."""
    nodes, elems, hanging, mode = {}, [], set(), None
    boundary = None
    for line in open(path):
        s = line.strip()
        if not s or s.startswith("**"):
            continue
        if s.startswith("*"):
            k = s.upper().replace(" ", "")
            mode = ("N" if k.startswith("*NODE,") or k == "*NODE" else
                    "E" if k.startswith("*ELEMENT") else
                    "H" if k.startswith("*NSET,NSET=HANGING") else
                    "B" if k.startswith("*NSET,NSET=BOUNDARY") else None)
            if mode == "B":
                boundary = set()
            continue
        f = [x for x in s.split(",") if x.strip()]
        if mode == "N":
            nodes[int(f[0])] = np.array([float(x) for x in f[1:4]])
        elif mode == "E":
            elems.append([int(x) for x in f])
        elif mode == "H":
            hanging.update(int(x) for x in f)
        elif mode == "B":
            boundary.update(int(x) for x in f)
    nodes["boundary"], nodes["hanging"] = boundary, hanging
    return nodes, elems, hanging


def boundary_faces(nodes, elems, pred):
    """(element, face number, node ids) of every boundary face (on one
    element only) for which pred(corner points, unit normal) holds."""
    count, found = {}, []
    for e in elems:
        for k, fc in enumerate(FACES):
            ids = tuple(e[1 + i] for i in fc)
            key = tuple(sorted(ids))
            count[key] = count.get(key, 0) + 1
            found.append((e[0], k + 1, ids, key))
    # a graded face is matched by no other face either: in tthex's decks a
    # boundary face also has every node in the BOUNDARY set, or hanging (a
    # boundary face's node can hang on a coarser neighbour's edge)
    bnd = nodes["boundary"]
    if bnd is not None:
        bnd = bnd | nodes["hanging"]
    out = []
    for e, k, ids, key in found:
        if count[key] != 1 or (bnd is not None and not all(i in bnd for i in ids)):
            continue
        x = [nodes[i] for i in ids]
        n = np.cross(x[2] - x[0], x[3] - x[1])
        if pred(x, n / np.linalg.norm(n)):
            out.append((e, k, ids))
    return out


def bore_faces(nodes, elems):
    """The bore's faces: boundary faces with a radial normal, inside the
    wall's mid radius (the facets' nodes lie on chords, not on r = a)."""
    C = CYL
    mid = 0.5 * (C["a"] + C["b"])

    def pred(x, n):
        c = np.mean(x, axis=0)
        rad = np.array([c[0], c[1], 0]) / math.hypot(c[0], c[1])
        # the facets' chords lie within 0.04 a of the bore at these sizes
        return (math.hypot(c[0], c[1]) < mid and abs(n @ rad) > 0.9 and
                all(math.hypot(p[0], p[1]) < C["a"] * 1.04 for p in x))
    return boundary_faces(nodes, elems, pred)


def add_step(path, case):
    nodes, elems, hanging = read_deck(path)
    free = [n for n in nodes if isinstance(n, int) and n not in hanging]
    eps = 1e-7
    fix = []  # (node, dof)
    if case == "plate":
        P = PLATE
        for n in free:
            x = nodes[n]
            for dof in range(3):
                if abs(x[dof]) < eps:
                    fix.append((n, dof + 1))
        load = boundary_faces(nodes, elems, lambda x, n: all(
            abs(p[1] - P["L"] / 2) < eps for p in x))
        pressure = -P["s"]  # tension
    else:
        C = CYL
        for n in free:
            x = nodes[n]
            if abs(x[0]) < eps:
                fix.append((n, 1))
            if abs(x[1]) < eps:
                fix.append((n, 2))
            if abs(x[2]) < eps or abs(x[2] - C["T"]) < eps:
                fix.append((n, 3))
        load = bore_faces(nodes, elems)
        pressure = C["p"]
    if not load:
        sys.exit(f"{path}: no element face on the loaded surface")
    with open(path, "a") as f:
        f.write("*STEP\n*STATIC\n*BOUNDARY\n")
        for n, d in fix:
            f.write(f"{n}, {d}, {d}, 0.\n")
        f.write("*DLOAD\n")
        for e, k, _ in load:
            f.write(f"{e}, P{k}, {pressure:.17g}\n")
        f.write("*NODE FILE\nU\n*EL FILE\nS\n*END STEP\n")
    return nodes, elems


def read_frd(path):
    """{'DISP': {node: 3 values}, 'STRESS': {node: 6 values}} from ccx's
    ASCII .frd (the stresses extrapolated to the nodes and averaged)."""
    out, cur = {}, None
    for line in open(path):
        if line.startswith(" -4"):
            name = line.split()[1]
            cur = out.setdefault(name, {}) if name in ("DISP", "STRESS") else None
        elif line.startswith(" -1") and cur is not None:
            n = int(line[3:13])
            vals = [float(line[13 + 12 * i:25 + 12 * i])
                    for i in range((len(line.rstrip("\n")) - 13) // 12)]
            cur[n] = vals
        elif line.startswith(" -3"):
            cur = None
    return out


def solve(inp, case):
    nodes, elems = add_step(inp, case)
    job = inp[:-4]
    t0 = time.time()
    r = subprocess.run(["ccx", "-i", job], capture_output=True, text=True,
                       env=ENV, cwd=os.path.dirname(inp) or ".")
    dt = time.time() - t0
    if r.returncode != 0 or "ERROR" in r.stdout:
        sys.exit(f"ccx {job} failed: {r.stdout[-800:]}")
    frd = read_frd(job + ".frd")
    return (nodes, elems), frd, dt


EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
         (0, 4), (1, 5), (2, 6), (3, 7)]


def edge_bands(case, nodes, elems):
    """Hexes and their mean edge length near the fine surface and far from
    it (plate: r < 3 and r > 8; cylinder: r < 1.1 and r > 1.6), the
    measure of how fine each mesher made the same size field."""
    X = np.array([[nodes[i] for i in e[1:9]] for e in elems])
    c = X.mean(axis=1)
    r = np.hypot(c[:, 0], c[:, 1])
    e = np.mean([np.linalg.norm(X[:, i] - X[:, j], axis=1) for i, j in EDGES], axis=0)
    near, far = ((r < 3), (r > 8)) if case == "plate" else ((r < 1.1), (r > 1.6))
    return dict(near_hexes=int(near.sum()), near_edge=float(e[near].mean()),
                far_hexes=int(far.sum()), far_edge=float(e[far].mean()))


def measure(case, deck, frd):
    nodes, elems = deck
    S, U = frd["STRESS"], frd["DISP"]
    if case == "plate":
        P = PLATE
        line = sorted((nodes[n][2], S[n][1]) for n in S
                      if abs(nodes[n][1]) < 1e-7 and
                      abs(math.hypot(nodes[n][0], nodes[n][1]) - P["r"]) < 1e-6)
        z = np.array([a for a, _ in line])
        s = np.array([b for _, b in line])
        mean = np.trapz(s, z) / (z[-1] - z[0])
        net = P["s"] * P["W"] / (P["W"] - 2 * P["r"])
        ref = kt_peterson(2 * P["r"] / P["W"])
        return dict(value=mean / net, ref=ref, peak=max(s) / net,
                    err=100 * abs(mean / net - ref) / ref,
                    **edge_bands(case, nodes, elems))
    C = CYL
    a, b, p = C["a"], C["b"], C["p"]
    hoop, ur = [], []
    bore = sorted(set(i for _, _, ids in bore_faces(nodes, elems) for i in ids))
    for n in bore:
        x = nodes[n]
        r = math.hypot(x[0], x[1])
        c, s_ = x[0] / r, x[1] / r
        sx, sy, sxy = S[n][0], S[n][1], S[n][3]
        hoop.append(sx * s_ * s_ - 2 * sxy * s_ * c + sy * c * c)
        ur.append(U[n][0] * c + U[n][1] * s_)
    ref_h = p * (b * b + a * a) / (b * b - a * a)
    ref_u = (1 + NU) * p * a ** 3 / (E * (b * b - a * a)) * ((1 - 2 * NU) + b * b / (a * a))
    h, u = float(np.mean(hoop)), float(np.mean(ur))
    return dict(value=h, ref=ref_h, ur=u, ur_ref=ref_u,
                err=100 * abs(h - ref_h) / ref_h,
                err_u=100 * abs(u - ref_u) / ref_u,
                **edge_bands(case, nodes, elems))


# ---- the variants -------------------------------------------------------


def tthex_mesh(tthex, work, name, case, h_far, h_fine, grade, extra=()):
    stl = os.path.join(work, name + ".stl")
    off = os.path.join(work, name + "_fine.off") if h_fine else None
    surface_files(case, h_far, h_fine, stl, off)
    out = os.path.join(work, name + ".tth")
    inp = os.path.join(work, name + "_c.inp")
    js = os.path.join(work, name + ".json")
    cmd = [tthex, "mesh", stl, "-o", out, "--edge-size", str(h_far),
           "--export", inp, "--json", js]
    if h_fine:
        cmd += ["--size", f"near:{off}:{h_fine}", "--grading", str(GRADING)]
    if grade:
        cmd += ["--grade", "--coarsen-ratio", "0.5"]
    cmd += list(extra)
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(" ".join(cmd) + ": " + r.stderr)
    info = json.load(open(js))
    info["mesh_seconds"] = time.time() - t0
    info["command"] = "tthex mesh SURFACE.stl -o OUT.tth --edge-size %g%s%s --export OUT.inp" % (
        h_far, f" --size near:FINE.off:{h_fine} --grading {GRADING}" if h_fine else "",
        " --grade --coarsen-ratio 0.5" if grade else "") + "".join(" " + x for x in extra)
    return out, inp, info


def run_case(tthex, work, case, plan, verify):
    rows = []

    def row(kind, label, inp, hexes, nodes_n, extra):
        deck, frd, dt = solve(inp, case)
        m = measure(case, deck, frd)
        rows.append(dict(case=case, kind=kind, label=label, hexes=hexes,
                         nodes=nodes_n, ccx_seconds=dt, **m, **extra))
        print(f"  {case} {kind:10s} {label:28s} hexes {hexes:7d} nodes {nodes_n:7d} "
              f"ccx {dt:6.1f} s  value {m['value']:.4f} err {m['err']:.2f} %", flush=True)

    # each tthex kind twice: TetGen's default quality bound (-q1.2) and -q2,
    # which in the thin plate makes far fewer tets (the bound, not the size
    # field, sets the tets there)
    for suffix, extra in (("", ()), (" q2", ("--radius-edge", "2"))):
        tag = "q" if suffix else ""
        for h in plan["uniform"]:
            name = f"{case}_u{tag}{h:g}"
            out, inp, info = tthex_mesh(tthex, work, name, case, h, None, False, extra)
            row("uniform" + suffix, f"--edge-size {h:g}", inp, info["hexes"],
                info["export"]["nodes"], quality(info, tthex, out, verify))
        for h_far, h_fine in plan["graded"]:
            label = f"{h_fine:g} -> {h_far:g}"
            name = f"{case}_g{tag}{h_fine:g}"
            out, inp, info = tthex_mesh(tthex, work, name, case, h_far, h_fine, False, extra)
            row("graded" + suffix, label, inp, info["hexes"], info["export"]["nodes"],
                quality(info, tthex, out, verify))
            name = f"{case}_c{tag}{h_fine:g}"
            out, inp, info = tthex_mesh(tthex, work, name, case, h_far, h_fine, True, extra)
            q = quality(info, tthex, out, verify)
            q["grade"] = info["grade"]
            row("coarsened" + suffix, label + " (constraints)", inp, info["hexes"],
                info["export"]["nodes"], q)
            exact = os.path.join(work, name + "_x.inp")
            subprocess.run([tthex, "export", out, "-o", exact, "--transition", "exact"],
                           check=True, capture_output=True)
            n_sub = sum(1 for _ in open(exact)
                        if re.match(r"^\d+, (\d+, ){7}\d+$", _.strip()))
            row("coarsened" + suffix, label + " (exact)", exact, info["hexes"],
                len(read_deck(exact)[0]) - 2, dict(q, deck_hexes=n_sub))
    for h_far, h_fine in plan["graded"]:
        inp = os.path.join(work, f"{case}_gmsh{h_fine:g}.inp")
        hexes, nn, _ = gmsh_deck(case, h_far, h_fine, inp)
        row("gmsh", f"{h_fine:g} -> {h_far:g}", inp, hexes, nn,
            deck_quality(tthex, inp, verify))
    return rows


def quality(info, tthex, mesh, verify):
    q = dict(sj_min=info["quality"]["scaled_jacobian_min"], inverted=info["inverted"],
             mesh_seconds=info["mesh_seconds"], command=info["command"])
    if verify:
        r = subprocess.run([tthex, "verify", mesh, "--elasticity-only"],
                           capture_output=True, text=True)
        q["patch_test"] = "pass" if r.returncode == 0 else f"FAIL ({r.returncode})"
    return q


def deck_quality(tthex, inp, verify):
    """gmsh's hexes measured as tthex's are: tthex quality and verify read
    the deck (an independent mesher's output through the same metrics)."""
    js = inp + ".quality.json"
    subprocess.run([tthex, "quality", inp, "--json", js], check=True, capture_output=True)
    d = json.load(open(js))
    q = dict(sj_min=d["metrics"]["scaled_jacobian"]["min"], inverted=d["inverted"])
    if verify:
        r = subprocess.run([tthex, "verify", inp, "--elasticity-only"],
                           capture_output=True, text=True)
        q["patch_test"] = "pass" if r.returncode == 0 else f"FAIL ({r.returncode})"
    return q


def main():
    tthex, work, out = sys.argv[1:4]
    quick = "--quick" in sys.argv
    verify = "--no-verify" not in sys.argv
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    plans = {
        "plate": dict(uniform=[1.0] if quick else [1.0, 0.6, 0.4, 0.25],
                      graded=[(1.0, 0.25)] if quick else
                      [(1.0, 0.6), (1.0, 0.4), (1.0, 0.25), (1.0, 0.15)]),
        "cylinder": dict(uniform=[0.5] if quick else [0.5, 0.35, 0.25],
                         graded=[(0.5, 0.15)] if quick else
                         [(0.5, 0.35), (0.5, 0.25), (0.5, 0.15), (0.5, 0.08)]),
    }
    t0 = time.time()
    rows = []
    for case in ("plate", "cylinder"):
        rows += run_case(tthex, work, case, plans[case], verify)
    gmsh.finalize()
    json.dump(dict(rows=rows, seconds=time.time() - t0, plans=plans,
                   plate=PLATE, cylinder=CYL, E=E, nu=NU, grading=GRADING),
              open(out, "w"), indent=1)


if __name__ == "__main__":
    main()
