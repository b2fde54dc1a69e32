#!/usr/bin/python3
"""The meshing study (issue 15): every sample meshed seven ways, with the
default smoothing, side by side.

- kept:     tthex mesh SAMPLE                  (TetGen on the input triangles)
- slid:     tthex mesh SAMPLE --slide-curved 20 (the nodes of curved patches
            and creases sliding on them while smoothing)
- remeshed: tthex mesh SAMPLE --remesh         (the surface remeshed first)
- remeshed+slid, cgal+slid: the same with --slide-curved 20
- cgal:     tthex mesh SAMPLE --mesher cgal    (CGAL Mesh_3)
- gmsh:     gmsh 4.8 on the same triangles as the peer: classifySurfaces (40
            deg) + createGeometry, a volume mesh at the input's mean edge
            length (Mesh_3's default size here too), all-hex subdivision
            (Mesh.SubdivisionAlgorithm 2, SecondOrderLinear 1), no smoothing.

Per row: tets, hexes, the smoothed min / mean scaled Jacobian, hexes under
0.2 (counted by VTK's vtkMeshQuality on the written .vtu: an independent
check of tthex's own figure), the surface cap of the smoother (the worst
boundary corner the fixed boundary allows, from the mesh JSON), Hausdorff /
diagonal and volume change (tthex's fidelity stage; not measured for gmsh),
seconds per stage. A run that tthex refuses (for example above the
--max-hexes estimate) is a row with the refusal's message.

usage: bench/meshing_study.py TTHEX WORKDIR OUT_JSON [SAMPLE ...] [--only=KIND[,KIND]]
       bench/meshing_study.py --report OUT_JSON ...  (the markdown table)
"""
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")
SAMPLES = ["cube.off", "cross.off", "joint.off", "part1.stl", "hinge.stl",
           "fandisk.off", "femur.off"]
SLIDE = ["--slide-curved", "20"]
PIPELINES = [("kept", []), ("slid", SLIDE), ("remeshed", ["--remesh"]),
             ("remeshed+slid", ["--remesh"] + SLIDE), ("cgal", ["--mesher", "cgal"]),
             ("cgal+slid", ["--mesher", "cgal"] + SLIDE)]
TIMEOUT = 1800  # s per run: a run past it is a row saying so


def vtk_under(path, floor=0.2):
    """(hexes under floor, min) of the hexes' scaled Jacobian, by VTK."""
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    q = vtk.vtkMeshQuality()
    q.SetInputConnection(r.GetOutputPort())
    q.SetHexQualityMeasureToScaledJacobian()
    q.Update()
    from vtk.util.numpy_support import vtk_to_numpy
    out = q.GetOutput()
    sj = vtk_to_numpy(out.GetCellData().GetArray("Quality"))
    hexes = vtk_to_numpy(out.GetCellTypesArray()) == 12
    return int((sj[hexes] < floor).sum()), float(sj[hexes].min())


def tthex_row(tthex, work, sample, kind, flags):
    stem = os.path.join(work, f"{os.path.splitext(sample)[0]}_{kind}")
    cmd = [tthex, "mesh", os.path.join(DATA, sample), "-o", stem + ".vtu",
           "--json", stem + ".json"] + flags
    t0 = time.time()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return dict(sample=sample, kind=kind, refused=f"stopped after {TIMEOUT} s")
    wall = time.time() - t0
    if r.returncode != 0:
        line = (r.stderr.strip().splitlines() or ["?"])[-1]
        return dict(sample=sample, kind=kind, refused=line, wall=wall)
    d = json.load(open(stem + ".json"))
    under, vmin = vtk_under(stem + ".vtu")
    s = d["seconds"]
    row = dict(sample=sample, kind=kind, tets=d["tets"], hexes=d["hexes"],
               sj_min=d["quality"]["scaled_jacobian_min"],
               sj_mean=d["quality"]["scaled_jacobian_mean"], vtk_min=vmin,
               under_02=under, inverted=d["inverted"], cap=d.get("smooth_surface_cap"),
               hausdorff_rel=d.get("hausdorff_rel"), volume_change_pct=d.get("volume_change_pct"),
               features=f"{d['feature_edges_kept']}/{d['feature_edges']}"
               if "feature_edges" in d else None,
               mesh_s=s.get("tetrahedralize", 0) + s.get("remesh", 0),
               smooth_s=s.get("smooth", 0), total_s=s["total"], wall=wall)
    os.remove(stem + ".vtu")  # the big ones would fill the disk
    return row


def read_off(path):
    """An OFF surface's points and triangles (gmsh reads STL, not OFF)."""
    tok = open(path).read().split()
    n, m = int(tok[1]), int(tok[2])
    p = np.array(tok[4:4 + 3 * n], float).reshape(-1, 3)
    t = np.array(tok[4 + 3 * n:4 + 3 * n + 4 * m], int).reshape(-1, 4)[:, 1:]
    return p, t


def write_stl(p, t, path):
    with open(path, "w") as f:
        f.write("solid s\n")
        for a, b, c in t:
            n = np.cross(p[b] - p[a], p[c] - p[a])
            n /= np.linalg.norm(n) or 1
            f.write(f"facet normal {n[0]} {n[1]} {n[2]}\nouter loop\n")
            for v in (a, b, c):
                f.write(f"vertex {p[v][0]:.17g} {p[v][1]:.17g} {p[v][2]:.17g}\n")
            f.write("endloop\nendfacet\n")
        f.write("endsolid s\n")


def mean_edge(stl):
    import gmsh
    gmsh.clear()
    gmsh.merge(stl)
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    p = np.array(xyz).reshape(-1, 3)
    idx = {int(t): i for i, t in enumerate(tags)}
    _, en = gmsh.model.mesh.getElementsByType(2)
    t = np.array([idx[int(v)] for v in en]).reshape(-1, 3)
    e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    return float(np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1).mean())


def gmsh_row(tthex, work, sample):
    import gmsh
    stem = os.path.join(work, f"{os.path.splitext(sample)[0]}_gmsh")
    src = os.path.join(DATA, sample)
    stl = src
    if sample.endswith(".off"):
        stl = stem + "_in.stl"
        write_stl(*read_off(src), stl)
    h = mean_edge(stl)
    gmsh.clear()
    t0 = time.time()
    try:
        gmsh.merge(stl)
        gmsh.model.mesh.classifySurfaces(40 * np.pi / 180, True, True, np.pi)
        gmsh.model.mesh.createGeometry()
        loop = gmsh.model.geo.addSurfaceLoop([e[1] for e in gmsh.model.getEntities(2)])
        gmsh.model.geo.addVolume([loop])
        gmsh.model.geo.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0)
        gmsh.model.mesh.generate(3)
        tets = len(gmsh.model.mesh.getElementsByType(4)[0])
        t_mesh = time.time() - t0
        gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 2)
        gmsh.option.setNumber("Mesh.SecondOrderLinear", 1)
        gmsh.model.mesh.refine()
        gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 0)
        gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
        gmsh.write(stem + ".msh")
    except Exception as e:  # gmsh raises plain Exceptions
        return dict(sample=sample, kind="gmsh", refused=f"gmsh: {e}")
    total = time.time() - t0
    subprocess.run([tthex, "convert", stem + ".msh", stem + ".vtu"], check=True,
                   capture_output=True)
    subprocess.run([tthex, "quality", stem + ".vtu", "--json", stem + ".q.json"],
                   check=True, capture_output=True)
    q = json.load(open(stem + ".q.json"))
    under, vmin = vtk_under(stem + ".vtu")
    for ext in (".msh", ".vtu"):
        os.remove(stem + ext)
    sj = q["metrics"]["scaled_jacobian"]
    return dict(sample=sample, kind="gmsh", tets=tets, hexes=q["elements"],
                sj_min=sj["min"], sj_mean=sj["mean"], vtk_min=vmin, under_02=under,
                inverted=q["inverted"], mesh_s=t_mesh, smooth_s=0, total_s=total,
                size=h)


def report(rows):
    """The markdown table of docs/meshing.md."""
    def f(x, fmt):
        return "-" if x is None else fmt % x
    out = ["| sample | pipeline | tets | hexes | min SJ | mean SJ | under 0.2 (VTK) | inverted | "
           "surface cap | Hausdorff / diag | volume % | features kept | mesh s | smooth s | total s |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "refused" in r:
            out.append(f"| {r['sample']} | {r['kind']} | refused: {r['refused']} |" + " |" * 12)
            continue
        out.append("| {} | {} | {:,} | {:,} | {} | {} | {:,} | {} | {} | {} | {} | {} | {} | {} | {} |"
                   .format(r["sample"], r["kind"], r["tets"], r["hexes"], f(r["sj_min"], "%.3g"),
                           f(r["sj_mean"], "%.3f"), r["under_02"], r["inverted"],
                           f(r.get("cap"), "%.3g"), f(r.get("hausdorff_rel"), "%.1e"),
                           f(r.get("volume_change_pct"), "%+.3f"), r.get("features") or "-",
                           f(r["mesh_s"], "%.1f"), f(r["smooth_s"], "%.1f"),
                           f(r["total_s"], "%.1f")))
    return "\n".join(out)


def main():
    if sys.argv[1] == "--report":  # one table from one or more runs' JSON
        print(report([r for path in sys.argv[2:] for r in json.load(open(path))["rows"]]))
        return
    tthex, work, out = sys.argv[1:4]
    # --only=KIND[,KIND]: some pipelines (kept, slid, remeshed, cgal, gmsh, ...) alone
    only = [a.split("=", 1)[1].split(",") for a in sys.argv[4:] if a.startswith("--only=")]
    kinds = only[0] if only else [k for k, _ in PIPELINES] + ["gmsh"]
    samples = [a for a in sys.argv[4:] if not a.startswith("--only=")] or SAMPLES
    import gmsh
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    rows, t0 = [], time.time()
    for sample in samples:
        runs = [lambda k=k, f=f: tthex_row(tthex, work, sample, k, f)
                for k, f in PIPELINES if k in kinds]
        if "gmsh" in kinds:
            runs.append(lambda: gmsh_row(tthex, work, sample))
        for run in runs:
            r = run()
            rows.append(r)
            print(json.dumps(r), flush=True)
            json.dump(dict(rows=rows, seconds=time.time() - t0), open(out, "w"), indent=1)
    gmsh.finalize()


if __name__ == "__main__":
    main()
