#!/usr/bin/env bash
# Quality benchmark: tthex's hex metrics vs VTK's vtkMeshQuality (Verdict) on
# the same .vtu file, side by side in the same run; file reading not timed.
#
#   bench/quality_vs_vtk.sh [N]        (N^3 hexes, default N=160: 4,096,000)
#
# Writes a jittered N^3 hex grid as .vtu (Float64 points, raw appended data),
# then
#   tthex:  build/bench/quality_bench on that file (TTHEX_BENCH_MESH), every
#           metric (21 columns) and the scaled Jacobian alone, 1 thread and
#           all cores;
#   VTK:    vtkMeshQuality on the same file read with vtkXMLUnstructuredGrid-
#           Reader: the scaled Jacobian alone, and the 14 Verdict hex measures
#           tthex computes (one filter run each, as VTK computes one measure
#           per run), with VTK's SMP backend limited to 1 thread and then at
#           its default;
# and prints hexes/s for each and the ratios.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${TTHEX_BUILD:-$root/build}"
bench="${QUALITY_BENCH:-$build/bench/quality_bench}"
n="${1:-160}"
work="${WORK:-$(mktemp -d)}"
[ -x "$bench" ] || { echo "no $bench (build the quality_bench target)"; exit 1; }
vtu="$work/grid$n.vtu"

echo "# writing $vtu ($n^3 hexes) ..."
/usr/bin/python3 - "$n" "$vtu" <<'EOF'
import sys
import numpy as np
import vtk
from vtk.util import numpy_support as ns
n, path = int(sys.argv[1]), sys.argv[2]
rng = np.random.default_rng(1)
i, j, k = np.meshgrid(np.arange(n + 1), np.arange(n + 1), np.arange(n + 1), indexing="ij")
pts = np.stack([i.T.ravel(), j.T.ravel(), k.T.ravel()], axis=1).astype(np.float64)
pts += rng.uniform(-0.25, 0.25, pts.shape)
def nid(a, b, c):
    return (c * (n + 1) + b) * (n + 1) + a
a, b, c = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
a, b, c = a.T.ravel(), b.T.ravel(), c.T.ravel()
conn = np.stack([nid(a, b, c), nid(a + 1, b, c), nid(a + 1, b + 1, c), nid(a, b + 1, c),
                 nid(a, b, c + 1), nid(a + 1, b, c + 1), nid(a + 1, b + 1, c + 1),
                 nid(a, b + 1, c + 1)], axis=1).astype(np.int64)
cells = np.hstack([np.full((conn.shape[0], 1), 8, np.int64), conn]).ravel()
ca = vtk.vtkCellArray()
ca.SetCells(conn.shape[0], ns.numpy_to_vtkIdTypeArray(cells, deep=True))
vp = vtk.vtkPoints()
vp.SetData(ns.numpy_to_vtk(pts, deep=True))
ug = vtk.vtkUnstructuredGrid()
ug.SetPoints(vp)
ug.SetCells(vtk.VTK_HEXAHEDRON, ca)
w = vtk.vtkXMLUnstructuredGridWriter()
w.SetFileName(path)
w.SetInputData(ug)
w.SetDataModeToAppended()
w.EncodeAppendedDataOff()
w.SetCompressorTypeToNone()
assert w.Write()
EOF

echo "# tthex (quality_bench on the file) ..."
TTHEX_BENCH_MESH="$vtu" "$bench" --benchmark_filter='BM_AllMetrics|BM_ScaledJacobian' \
  --benchmark_repetitions="${REPS:-3}" --benchmark_report_aggregates_only=true \
  --benchmark_format=json --benchmark_out="$work/tthex.json" >/dev/null

echo "# VTK vtkMeshQuality ..."
/usr/bin/python3 - "$vtu" "$work/tthex.json" <<'EOF'
import json
import sys
import time
import vtk
path, ours_json = sys.argv[1], sys.argv[2]
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(path)
r.Update()
ug = r.GetOutput()
n = ug.GetNumberOfCells()
MEASURES = ["Volume", "Jacobian", "ScaledJacobian", "Skew", "Taper", "Oddy",
            "Condition", "MaxAspectFrobenius", "Shear", "Shape", "Distortion",
            "EdgeRatio", "Stretch", "Diagonal"]
def run(measure):
    f = vtk.vtkMeshQuality()
    f.SetInputData(ug)
    getattr(f, "SetHexQualityMeasureTo" + measure)()
    t0 = time.perf_counter()
    f.Update()
    return time.perf_counter() - t0
def vtk_rates():
    sj = min(run("ScaledJacobian") for _ in range(2))
    full = sum(run(m) for m in MEASURES)
    return n / sj, n / full
smp = vtk.vtkSMPTools
default_threads = smp.GetEstimatedNumberOfThreads()
smp.Initialize(1)
v1_sj, v1_all = vtk_rates()
smp.Initialize(default_threads)
vn_sj, vn_all = vtk_rates()

ours = {}
for b in json.load(open(ours_json))["benchmarks"]:
    if b.get("aggregate_name", "mean") != "median" and "aggregate_name" in b:
        continue
    name = b["run_name"] if "run_name" in b else b["name"]
    ours[name] = b["items_per_second"]
def get(prefix, threads):
    for k, v in ours.items():
        if k.startswith(prefix) and ("threads:%d" % threads) in k:
            return v
    return float("nan")
hw = max(int(k.split("threads:")[1].split("/")[0]) for k in ours if "threads:" in k)
print("hexes: %d   VTK %s SMP backend %s (default %d threads)   tthex threads: 1, %d"
      % (n, vtk.vtkVersion.GetVTKVersion(), smp.GetBackend(), default_threads, hw))
print("%-38s %14s %14s %8s" % ("", "tthex hex/s", "VTK hex/s", "ratio"))
rows = [
    ("scaled Jacobian, 1 thread", get("BM_ScaledJacobian", 1), v1_sj),
    ("scaled Jacobian, all cores", get("BM_ScaledJacobian", hw), vn_sj),
    ("all metrics (VTK: 14 runs), 1 thread", get("BM_AllMetrics", 1), v1_all),
    ("all metrics (VTK: 14 runs), all cores", get("BM_AllMetrics", hw), vn_all),
]
for name, a, b in rows:
    print("%-38s %14.4g %14.4g %7.2fx" % (name, a, b, a / b))
print("tthex scaling 1 -> %d threads: scaled Jacobian %.2fx, all metrics %.2fx"
      % (hw, get("BM_ScaledJacobian", hw) / get("BM_ScaledJacobian", 1),
         get("BM_AllMetrics", hw) / get("BM_AllMetrics", 1)))
EOF
