#!/usr/bin/python3
"""Cross-check `tthex quality --cells` against VTK's vtkMeshQuality (Verdict).

Writes .vtu files with Float64 points (a regular grid, a randomly distorted
grid, independent random hexes with inverted ones, Verdict's reference hexes
and degenerate hexes), runs `$TTHEX quality FILE --cells OUT.csv` and compares
each cell's metrics with vtkMeshQuality's on the same file, to 1e-9 relative.
Volume is compared with Verdict's reference values only (VTK 9.1's hex volume
is an older approximation). Prints 'N passed, M failed'; exit 1 on failure.
"""
import csv
import math
import os
import random
import subprocess
import sys
import tempfile

import vtk

TTHEX = os.environ.get("TTHEX", "tthex")
REL = 1e-9
ABS = 1e-12  # values that are zero up to rounding (skew of a cube, ...)
VERDICT_MAX = 1e30

HEX_COLUMNS = ("volume,jacobian,scaled_jacobian,skew,taper,oddy,condition,"
               "max_aspect_frobenius,shear,shape,distortion,edge_ratio,stretch,"
               "diagonal,detj_centroid,detj_gauss_min,detj_corner_min,"
               "kk_aspect_ratio_max,kk_skew_min_deg,kk_skew_max_deg,dp").split(",")
VTK_HEX = {
    "jacobian": "Jacobian",
    "scaled_jacobian": "ScaledJacobian",
    "skew": "Skew",
    "taper": "Taper",
    "oddy": "Oddy",
    "condition": "Condition",
    "max_aspect_frobenius": "MaxAspectFrobenius",
    "shear": "Shear",
    "shape": "Shape",
    "distortion": "Distortion",
}
VTK_TET = {
    "aspect_ratio": "AspectRatio",
    "radius_ratio": "RadiusRatio",
    "min_dihedral_deg": "MinAngle",
    "scaled_jacobian": "ScaledJacobian",
    "volume": "Volume",
}

passed = 0
failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        if failed <= 40:
            print("FAIL:", what)


def vtk91_sentinel(metric, ours, ref):
    """Known VTK 9.1 (older Verdict) differences on degenerate hexes, where
    current Verdict (and tthex) return VERDICT_DBL_MAX = 1e30: VTK 9.1
    returns condition / max_aspect_frobenius = 1e30 / 3 and distortion = NaN
    (0/0). Both mean 'degenerate'; they are counted, not failed."""
    if ours != VERDICT_MAX:
        return False
    if metric in ("condition", "max_aspect_frobenius"):
        return abs(ref - VERDICT_MAX / 3) <= 1e-9 * VERDICT_MAX
    if metric == "distortion":
        return math.isnan(ref)
    return False


sentinels = {}


def close(a, b, rel=REL, abs_tol=ABS):
    if math.isnan(a) or math.isnan(b):
        return False
    return abs(a - b) <= rel * max(abs(a), abs(b)) + abs_tol


def write_vtu(path, points, cells, cell_type):
    pts = vtk.vtkPoints()
    pts.SetDataTypeToDouble()
    for p in points:
        pts.InsertNextPoint(p)
    ug = vtk.vtkUnstructuredGrid()
    ug.SetPoints(pts)
    n = 8 if cell_type == vtk.VTK_HEXAHEDRON else 4
    for c in cells:
        assert len(c) == n
        ug.InsertNextCell(cell_type, n, list(c))
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(ug)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToNone()
    if not w.Write():
        raise RuntimeError("cannot write " + path)


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def vtk_quality(ug, measure, tets=False):
    f = vtk.vtkMeshQuality()
    f.SetInputData(ug)
    getattr(f, ("SetTetQualityMeasureTo" if tets else
                "SetHexQualityMeasureTo") + measure)()
    f.Update()
    a = f.GetOutput().GetCellData().GetArray("Quality")
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]


def run_tthex(path, out_csv):
    r = subprocess.run([TTHEX, "quality", path, "--cells", out_csv],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        check(False, "tthex quality %s: exit %d: %s" % (path, r.returncode,
                                                       r.stderr.strip()))
        return None, None
    with open(out_csv, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in row] for row in rows[1:]]


def unit_cube(o=(0, 0, 0), h=(1, 1, 1)):
    c = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
         (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    return [(o[0] + h[0] * x, o[1] + h[1] * y, o[2] + h[2] * z) for x, y, z in c]


def grid(nx, ny, nz, h=(1.0, 1.0, 1.0), jitter=0.0, rng=None):
    pts = []
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                p = [i * h[0], j * h[1], k * h[2]]
                if jitter:
                    p = [p[d] + rng.uniform(-jitter, jitter) * h[d] for d in range(3)]
                pts.append(tuple(p))

    def idx(i, j, k):
        return (k * (ny + 1) + j) * (nx + 1) + i
    cells = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                cells.append((idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k),
                              idx(i, j + 1, k), idx(i, j, k + 1), idx(i + 1, j, k + 1),
                              idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)))
    return pts, cells


REGRESSION_HEX = [(-.2, -.7, -.3), (-.7, .4, -.6), (-.5, .5, .3), (-.3, -.5, .5),
                  (.5, -.8, -.2), (.4, .4, -.6), (.2, .5, .2), (.5, -.3, .8)]
FLAT_HEX = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
            (0.1, 0.1, 0), (0.9, 0.1, 0), (0.9, 0.9, 0), (0.1, 0.9, 0)]
INSIDE_OUT = [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
              (0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]


def separate_hexes(hexes):
    pts, cells = [], []
    for h in hexes:
        cells.append(tuple(range(len(pts), len(pts) + 8)))
        pts.extend(h)
    return pts, cells


def compare_hex_file(name, pts, cells, tmp, verdict_volume=None):
    path = os.path.join(tmp, name + ".vtu")
    write_vtu(path, pts, cells, vtk.VTK_HEXAHEDRON)
    header, rows = run_tthex(path, os.path.join(tmp, name + ".csv"))
    if rows is None:
        return
    check(header == ["id"] + HEX_COLUMNS, name + ": CSV header " + ",".join(header))
    check(len(rows) == len(cells), "%s: %d rows for %d cells" % (name, len(rows), len(cells)))
    check(all(int(r[0]) == i + 1 for i, r in enumerate(rows)),
          name + ": ids in file order, counted from 1 (docs/formats.md)")
    check(all(not math.isnan(v) and abs(v) <= VERDICT_MAX for r in rows for v in r),
          name + ": every value defined (no NaN, |v| <= 1e30)")
    ug = read_vtu(path)
    check(ug.GetNumberOfCells() == len(cells), name + ": VTK reads the file back")
    col = {c: i + 1 for i, c in enumerate(HEX_COLUMNS)}
    for metric, measure in VTK_HEX.items():
        ref = vtk_quality(ug, measure)
        bad = []
        for i in range(len(cells)):
            ours = rows[i][col[metric]]
            if close(ours, ref[i]):
                continue
            if vtk91_sentinel(metric, ours, ref[i]):
                sentinels[metric] = sentinels.get(metric, 0) + 1
                continue
            bad.append((i, ours, ref[i]))
        check(not bad, "%s: %s differs from vtkMeshQuality in %d of %d cells, "
              "first %s" % (name, metric, len(bad), len(cells), bad[:3]))
    if verdict_volume:
        for i, v in verdict_volume.items():
            check(close(rows[i][col["volume"]], v, 1e-8, 1e-8),
                  "%s: cell %d volume %r, Verdict %r" % (name, i, rows[i][col["volume"]], v))


def compare_tet_file(name, pts, cells, tmp):
    path = os.path.join(tmp, name + ".vtu")
    write_vtu(path, pts, cells, vtk.VTK_TETRA)
    header, rows = run_tthex(path, os.path.join(tmp, name + ".csv"))
    if rows is None:
        return
    cols = ["volume", "aspect_ratio", "radius_ratio", "min_dihedral_deg", "scaled_jacobian"]
    check(header == ["id"] + cols, name + ": CSV header " + ",".join(header))
    check(len(rows) == len(cells), name + ": one row per tet")
    ug = read_vtu(path)
    for metric, measure in VTK_TET.items():
        ref = vtk_quality(ug, measure, tets=True)
        k = cols.index(metric) + 1
        bad = [(i, rows[i][k], ref[i]) for i in range(len(cells)) if not close(rows[i][k], ref[i])]
        check(not bad, "%s: tet %s differs from vtkMeshQuality in %d of %d, first %s"
              % (name, metric, len(bad), len(cells), bad[:3]))


def main():
    rng = random.Random(20261)
    with tempfile.TemporaryDirectory() as tmp:
        # regular, anisotropic grid
        pts, cells = grid(6, 5, 4, h=(1.0, 0.5, 2.0))
        compare_hex_file("grid", pts, cells, tmp)
        # randomly distorted grid (some hexes get tangled)
        pts, cells = grid(12, 12, 12, jitter=0.35, rng=rng)
        compare_hex_file("distorted_grid", pts, cells, tmp)
        # independent random hexes, strongly perturbed: includes inverted ones
        hexes = []
        for n in range(600):
            amp = 0.15 if n < 300 else 0.6
            s = 10 ** rng.uniform(-3, 3)  # sizes over six orders of magnitude
            hexes.append([tuple(s * (c + rng.uniform(-amp, amp)) for c in p)
                          for p in unit_cube()])
        pts, cells = separate_hexes(hexes)
        compare_hex_file("random_hexes", pts, cells, tmp)
        # Verdict's reference hexes, inverted and degenerate ones
        cube = unit_cube()
        wedge = list(cube)
        wedge[7], wedge[6] = wedge[4], wedge[5]        # face collapsed to an edge
        needle = list(cube)
        needle[1] = needle[0]                          # one edge collapsed
        point = [(1.0, 2.0, 3.0)] * 8                  # all corners coincident
        sheared = [(x + 3 * z, y, z) for x, y, z in cube]
        bowtie = list(cube)
        bowtie[6], bowtie[7] = bowtie[7], bowtie[6]    # twisted top face
        special = [REGRESSION_HEX, cube, FLAT_HEX, INSIDE_OUT, wedge, needle,
                   point, sheared, bowtie]
        pts, cells = separate_hexes(special)
        compare_hex_file("special_hexes", pts, cells, tmp,
                         verdict_volume={0: 0.81566666667, 1: 1.0, 2: 0.0, 3: -1.0})
        # tets
        tets = []
        for n in range(300):
            base = [(0, 0, 0), (1, 0, 0), (0.5, 0.9, 0), (0.5, 0.3, 0.8)]
            tets.append([tuple(c + rng.uniform(-0.3, 0.3) for c in p) for p in base])
        tets.append([(-5, -5, -5), (-5, 5, -5), (-5, -5, 5), (5, -5, -5)])
        pts, cells = [], []
        for t in tets:
            cells.append(tuple(range(len(pts), len(pts) + 4)))
            pts.extend(t)
        compare_tet_file("tets", pts, cells, tmp)
    for m, n in sorted(sentinels.items()):
        print("note: %s: %d degenerate cells where VTK 9.1 differs from current "
              "Verdict's 1e30 (1e30/3 or NaN)" % (m, n))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
