"""The Python module (python/, docs/python.md) with Debian's python3 and
pytest: the pipeline on a sample, array round trips, quality against the
CLI's --cells CSV bit for bit, errors for malformed arrays and files, meshio
round trips read back by VTK, progress and the GIL.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH=build/python, TTHEX (the
built command line) and TTHEX_SRC set."""
import csv
import os
import subprocess
import threading

import numpy as np
import pytest

import tthex

SRC = os.environ.get("TTHEX_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(SRC, "data")
TTHEX = os.environ.get("TTHEX", "tthex")


@pytest.fixture(scope="module")
def joint():
    """data/joint.off meshed as tthex mesh does (edge size 4: ~20k hexes)."""
    return tthex.mesh(os.path.join(DATA, "joint.off"), edge_size=4.0, iterations=5)


def graded(tmp_path_factory=None):
    """A 6x6x6 box coarsened in a corner region: transition elements."""
    m = tthex.generate_box(6, 6, 6, 6.0, 6.0, 6.0)
    r = tthex.coarsen(m, region=["box:0,0,0,3,3,3"], passes=3)
    assert r["merged"] > 0
    return m


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


# ---- the pipeline ------------------------------------------------------------

def test_pipeline_on_joint(joint, tmp_path):
    m = joint
    assert isinstance(m, tthex.HexMesh)
    assert m.num_cells == 4 * m.report["tets"]  # 4 hexes per tet
    assert m.points.shape == (m.num_nodes, 3) and m.points.dtype == np.float64
    assert m.hexes.shape == (m.num_cells, 8) and m.hexes.max() < m.num_nodes
    topo = m.check_topology()
    assert topo["ok"], topo["problems"]
    q = tthex.quality(m)
    assert set(q) == set(tthex.hex_metric_names)
    assert q["scaled_jacobian"].min() > 0  # smoothing never inverts
    smooth = m.report["smooth"]
    assert smooth["after"]["scaled_jacobian_mean"] >= smooth["before"]["scaled_jacobian_mean"]
    # the dicing's volume is the tets' and smoothing keeps the boundary
    assert abs(q["volume"].sum() - smooth["before"]["volume"]) < 1e-6 * q["volume"].sum()
    assert smooth["surface_nodes"] + smooth["curve_nodes"] == 0
    # the command line on the same input gives the same mesh size
    out = tmp_path / "cli.vtu"
    subprocess.run([TTHEX, "mesh", os.path.join(DATA, "joint.off"), "-o", str(out),
                    "--edge-size", "4", "--iterations", "5"], check=True,
                   capture_output=True)
    cli = tthex.read(str(out))
    assert cli.num_cells == m.num_cells and cli.num_nodes == m.num_nodes
    assert np.array_equal(cli.hexes, m.hexes)
    assert np.array_equal(bits(cli.points), bits(m.points))


def test_remeshed_pipeline_is_the_cli_one(tmp_path):
    # remesh=True runs TetGen as tthex mesh --remesh does (-Y: the remeshed
    # triangles kept), so the two give the same mesh
    cube = os.path.join(DATA, "cube.off")
    m = tthex.mesh(cube, remesh=True, edge_size=0.5, iterations=2)
    assert m.report["tetgen_switches"].startswith("pzYq1.2")
    out = tmp_path / "cli.vtu"
    subprocess.run([TTHEX, "mesh", cube, "-o", str(out), "--remesh",
                    "--edge-size", "0.5", "--iterations", "2"], check=True,
                   capture_output=True)
    cli = tthex.read(str(out))
    assert np.array_equal(cli.hexes, m.hexes)
    assert np.array_equal(bits(cli.points), bits(m.points))
    # the default keeps TetGen's boundary splits
    s = tthex.read_surface(cube)
    tthex.require_solid(s)
    assert "Y" not in tthex.tetrahedralize(s).report["tetgen_switches"]
    assert tthex.tetrahedralize(s, split_boundary=False).report[
        "tetgen_switches"].startswith("pzYq")


def test_slid_pipeline_is_the_cli_one(tmp_path):
    # slide_curved=20 is tthex mesh --slide-curved 20: the curved nodes
    # slide, the volume changes a little, the same mesh bit for bit
    joint = os.path.join(DATA, "joint.off")
    m = tthex.mesh(joint, edge_size=4.0, iterations=1, slide_curved=20)
    smooth = m.report["smooth"]
    assert smooth["surface_nodes"] + smooth["curve_nodes"] > 0
    assert 0 < abs(smooth["volume_change_rel"]) < 1e-3
    out = tmp_path / "cli.vtu"
    subprocess.run([TTHEX, "mesh", joint, "-o", str(out), "--edge-size", "4",
                    "--iterations", "1", "--slide-curved", "20"], check=True,
                   capture_output=True)
    cli = tthex.read(str(out))
    assert np.array_equal(cli.hexes, m.hexes)
    assert np.array_equal(bits(cli.points), bits(m.points))


def test_stages_one_by_one(tmp_path):
    s = tthex.read_surface(os.path.join(DATA, "cube.off"))
    rep = tthex.check_solid(s)
    assert rep["ok"] and rep["volume"] > 0
    tthex.require_solid(s)
    tets = tthex.tetrahedralize(s, edge_size=0.3)
    assert "q1.2" in tets.report["tetgen_switches"]
    assert abs(tets.total_volume() - rep["volume"]) < 1e-9
    assert tthex.check_tets(tets)["ok"]
    hexes = tthex.dice(tets)
    rs = tthex.smooth(hexes, iterations=3)
    assert rs["after"]["inverted"] == 0
    path = tmp_path / "cube.tth"
    tthex.write(hexes, str(path))
    back = tthex.read(str(path))
    assert np.array_equal(bits(back.points), bits(hexes.points))
    r = tthex.coarsen(back, all=True)
    assert r["merged"] > 0 and back.num_cells < hexes.num_cells
    v = tthex.verify(back)
    assert v["passed"] and v["transition_cells"] > 0
    deck = tmp_path / "cube.inp"
    tthex.export(back, str(deck))
    assert "*ELEMENT" in deck.read_text().upper()
    tets_file = tmp_path / "tets.vtu"
    tthex.write(tets, str(tets_file))
    again = tthex.read_tets(str(tets_file))
    assert np.array_equal(again.tets, tets.tets)



def test_tetgen_point_budget():
    """TetGen's -S budget: the joint makes TetGen add 5,140 points; a budget
    of 1,000 is refused as InvalidInput, one it does not reach changes
    nothing."""
    s = tthex.read_surface(os.path.join(DATA, "joint.off"))
    tthex.require_solid(s)
    with pytest.raises(tthex.InvalidInput, match="budget of 1000 points"):
        tthex.tetrahedralize(s, max_added_points=1000)
    free = tthex.tetrahedralize(s)
    bounded = tthex.tetrahedralize(s, max_added_points=100000)
    assert "S100000" in bounded.report["tetgen_switches"]
    assert np.array_equal(bounded.tets, free.tets)
    with pytest.raises(tthex.InvalidInput, match="time limit"):
        tthex.tetrahedralize(s, time_limit_seconds=0.005)


def test_max_hexes_refused():
    """max_hexes, as tthex mesh's --max-hexes: a request whose estimate is
    above it is refused before TetGen; one that TetGen's refinement takes
    past it, after (the joint's 22,900 tets are 91,600 hexes, far above its
    estimate from the surface alone), or stopped by TetGen's -S budget of
    max_hexes / 16 points; mesh3_tetrahedralize and mesh() share it, and
    the default, 20,000,000, gives the budget of 1,250,000 points."""
    s = tthex.read_surface(os.path.join(DATA, "joint.off"))
    tthex.require_solid(s)
    with pytest.raises(tthex.InvalidInput,
                       match=r"tetrahedralize: about .* hexes estimated .* "
                             r"more than max_hexes 20000000"):
        tthex.tetrahedralize(s, edge_size=1e-3)
    # TetGen's -S budget, max_hexes / 16 points, stops it first here ...
    with pytest.raises(tthex.InvalidInput, match="budget of 3125 points"):
        tthex.tetrahedralize(s, max_hexes=50000)
    # ... and the count after it decides where the budget (5,625) held
    with pytest.raises(tthex.InvalidInput,
                       match="the mesher made 22900 tets, 91600 hexes, more "
                             "than max_hexes 90000"):
        tthex.tetrahedralize(s, max_hexes=90000)
    with pytest.raises(tthex.InvalidInput, match="max_hexes must be >= 1"):
        tthex.tetrahedralize(s, max_hexes=0)
    with pytest.raises(tthex.InvalidInput,
                       match="mesh3_tetrahedralize: about .* more than max_hexes 10:"):
        tthex.mesh3_tetrahedralize(s, max_hexes=10)
    with pytest.raises(tthex.InvalidInput, match="more than max_hexes 90000"):
        tthex.mesh(os.path.join(DATA, "joint.off"), max_hexes=90000)
    t = tthex.tetrahedralize(s, max_hexes=91600)  # the count itself passes
    assert t.num_tets == 22900
    assert 0 < t.report["hexes_estimate"] < 91600
    assert "S1250000" in tthex.tetrahedralize(s).report["tetgen_switches"]


def test_oversized_tets_bisected():
    """At max_volume 1.5e-5 TetGen's optimisation grows some of the joint's
    tets past the bound; they are bisected in the one run: the report
    counts them, and no tet is left over the bound."""
    s = tthex.read_surface(os.path.join(DATA, "joint.off"))
    tthex.require_solid(s)
    tets = tthex.tetrahedralize(s, max_volume=1.5e-5)
    assert tets.report["tets_oversized_bisected"] > 0
    assert "a0.000015S1250000O2" in tets.report["tetgen_switches"]  # one run, -O2
    p = tets.points[tets.tets]
    vol = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                    p[:, 3] - p[:, 0]) / 6
    assert vol.min() > 0 and vol.max() <= 1.5e-5


def test_mesh3_tetrahedralize():
    """CGAL Mesh_3 from Python: the cube's volume, valid tets, its report;
    a bad option is InvalidInput."""
    s = tthex.read_surface(os.path.join(DATA, "cube.off"))
    tthex.require_solid(s)
    tets = tthex.mesh3_tetrahedralize(s, edge_size=0.5)
    assert tets.report["edge_size"] == 0.5 and tets.report["min_dihedral"] > 5
    assert abs(tets.total_volume() - 8.0) < 8e-3
    assert tthex.check_tets(tets)["ok"]
    assert tthex.dice(tets).num_cells == 4 * tets.num_tets
    with pytest.raises(tthex.InvalidInput, match="radius-edge"):
        tthex.mesh3_tetrahedralize(s, radius_edge=1.5)

# ---- arrays --------------------------------------------------------------------

def test_arrays_are_views_and_round_trip():
    m = tthex.generate_box(3, 2, 2, 3.0, 2.0, 2.0)
    p = m.points
    assert not p.flags.owndata and p.flags.writeable
    assert m.hexes.flags.writeable is False
    p[0, 0] = -0.25  # a view: the mesh sees it
    assert m.points[0, 0] == -0.25
    p[0, 0] = 0.0
    again = tthex.HexMesh(m.points.copy(), m.hexes.astype(np.int64),
                          materials=np.arange(m.num_cells))
    assert np.array_equal(again.hexes, m.hexes)
    assert np.array_equal(again.materials, np.arange(m.num_cells))
    assert again.check_topology()["ok"]
    # the corners are VTK's hexahedron order: the unit-cube corner 6 is (1,1,1)
    c = tthex.HexMesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                       [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], [list(range(8))])
    assert tthex.quality(c)["scaled_jacobian"][0] == 1.0


def test_graded_mesh_slots_round_trip():
    m = graded()
    s = m.slots
    assert s.shape[1] == 3 and s.shape[0] > 0
    assert ((s[:, 1] >= 8) & (s[:, 1] <= 25)).all()
    alive = m.node_alive
    assert alive[s[:, 2]].all()
    again = tthex.HexMesh(m.points, m.hexes, materials=m.materials, slots=s)
    assert np.array_equal(again.slots, s)
    assert tthex.verify(again)["passed"]


def test_tet_mesh_from_arrays():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float32)
    t = tthex.TetMesh(pts, np.array([[0, 1, 2, 3]], dtype=np.uint8), materials=[7])
    assert t.points.dtype == np.float64 and t.materials.tolist() == [7]
    h = tthex.dice(t)
    assert h.num_cells == 4 and set(h.materials.tolist()) == {7}
    assert abs(tthex.quality(h)["volume"].sum() - 1 / 6) < 1e-15
    q = tthex.quality(t)
    assert set(q) == set(tthex.tet_metric_names)


# ---- quality against the command line ------------------------------------------

def cli_cells(path, tmp_path):
    """tthex quality --cells: the CSV's columns as float64. The CSV prints
    every double with std::to_chars (shortest round trip), so float() gives
    back the exact double."""
    out = tmp_path / "cells.csv"
    subprocess.run([TTHEX, "quality", str(path), "--cells", str(out)],
                   check=True, capture_output=True)
    with open(out) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {name: np.array([float(r[k]) for r in body]) for k, name in enumerate(head)}


@pytest.mark.parametrize("kind", ["diced", "graded"])
def test_quality_matches_cli_csv_bit_for_bit(kind, joint, tmp_path):
    m = joint if kind == "diced" else graded()
    path = tmp_path / "m.vtu"  # binary .vtu: the doubles exactly
    tthex.write(m, str(path))
    cli = cli_cells(path, tmp_path)
    q = tthex.quality(m)
    assert list(cli)[1:] == list(tthex.hex_metric_names)
    assert np.array_equal(cli["id"], np.arange(1, m.num_cells + 1))
    for name in tthex.hex_metric_names:
        assert np.array_equal(bits(q[name]), bits(cli[name])), name
    # and the tet metrics of a tet file
    s = tthex.read_surface(os.path.join(DATA, "cube.off"))
    tthex.require_solid(s)
    t = tthex.tetrahedralize(s, edge_size=0.4)
    tpath = tmp_path / "t.vtu"
    tthex.write(t, str(tpath))
    cli = cli_cells(tpath, tmp_path)
    qt = tthex.quality(t)
    for name in tthex.tet_metric_names:
        assert np.array_equal(bits(qt[name]), bits(cli[name])), name


# ---- errors ----------------------------------------------------------------------

GOOD_P = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                   [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
GOOD_H = np.arange(8).reshape(1, 8)


@pytest.mark.parametrize("points,hexes,kw,message", [
    (GOOD_P[:, :2], GOOD_H, {}, r"points: shape \(8, 2\), expected \(n, 3\)"),
    (GOOD_P.reshape(-1), GOOD_H, {}, "points: shape"),
    (GOOD_P, GOOD_H.astype(float), {}, "hexes: dtype float64, expected integers"),
    (GOOD_P, GOOD_H[:, :7], {}, r"hexes: shape \(1, 7\)"),
    (GOOD_P, GOOD_H + 1, {}, "hex 0 corner 7 names point 8, but there are 8 points"),
    (GOOD_P, GOOD_H - 1, {}, "is negative"),
    (np.where(GOOD_P == 1, np.nan, GOOD_P), GOOD_H, {}, "NaN or infinite"),
    (GOOD_P.astype(str), GOOD_H, {}, "expected real numbers"),
    (GOOD_P, GOOD_H, {"materials": [1, 2]}, r"materials: shape \(2,\), expected \(1,\)"),
    (GOOD_P, GOOD_H, {"slots": [[0, 7, 1]]}, "slot 7, expected 8-25"),
    (GOOD_P, GOOD_H, {"slots": [[0, 8, 1]]}, "slot 8 holds one of the hex's corners"),
    (GOOD_P, GOOD_H, {"slots": [[3, 8, 1]]}, "there are 1 hexes"),
    (GOOD_P, GOOD_H, {"node_ids": [0, 1, 2, 3, 4, 5, 6, 6]}, "node id 6 given to two points"),
    (None, GOOD_H, {}, "points: None is no array"),
    ([[0, 0, 0], [1, 0]], GOOD_H, {}, "points: not convertible to a NumPy array"),
    (GOOD_P, [[2**70] * 8], {}, "hexes: dtype object, expected integers"),
    (GOOD_P, np.full((1, 8), 2**63, dtype=np.uint64), {}, "out of range"),
    (GOOD_P, GOOD_H.astype(bool), {}, "hexes: dtype bool, expected integers"),
])
def test_malformed_hex_arrays_raise(points, hexes, kw, message):
    with pytest.raises(tthex.InvalidInput, match=message):
        tthex.HexMesh(points, hexes, **kw)


def test_malformed_tet_arrays_and_topology_raise():
    with pytest.raises(tthex.InvalidInput, match="tet 0 corner 3 names point 9"):
        tthex.TetMesh(GOOD_P, [[0, 1, 2, 9]])
    with pytest.raises(tthex.InvalidInput, match="expected integers"):
        tthex.TetMesh(GOOD_P, [["a", "b", "c", "d"]])
    # three hexes on one face: the adjacency refuses it
    p = np.vstack([GOOD_P, GOOD_P + [0, 0, 1], GOOD_P + [0, 0, -1]])
    h = [list(range(8)), [4, 5, 6, 7, 12, 13, 14, 15], [4, 5, 6, 7, 20, 21, 22, 23]]
    with pytest.raises(tthex.TopologyError):
        tthex.HexMesh(p, h)
    # an inverted tet is refused by dice, naming it, unless repaired
    t = tthex.TetMesh(GOOD_P[:4] * 0 + [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
                      [[0, 2, 1, 3]])
    with pytest.raises(tthex.InvalidInput, match="inverted.*repair=True"):
        tthex.dice(t)
    assert tthex.dice(t, repair=True).report["repaired"]


def test_malformed_files_and_options_raise(tmp_path):
    with pytest.raises(tthex.IoError):
        tthex.read(str(tmp_path / "missing.vtu"))
    bad = tmp_path / "bad.vtu"
    bad.write_text("<VTKFile type='UnstructuredGrid'><garbage")
    with pytest.raises(tthex.InvalidInput, match="bad.vtu"):
        tthex.read(str(bad))
    off = tmp_path / "open.off"
    off.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    s = tthex.read_surface(str(off))
    assert not tthex.check_solid(s)["ok"]
    with pytest.raises(tthex.TopologyError, match="open surface"):
        tthex.require_solid(s, "open.off")
    with pytest.raises(tthex.InvalidInput, match="unknown|extension"):
        tthex.write(tthex.generate_box(1, 1, 1), str(tmp_path / "x.xyz"))
    m = tthex.generate_box(2, 2, 2)
    with pytest.raises(tthex.InvalidInput, match="zzz"):
        tthex.smooth(m, method="zzz")
    with pytest.raises(tthex.InvalidInput, match="no node of the mesh is inside"):
        tthex.coarsen(m, region=["box:5,5,5,6,6,6"])
    with pytest.raises(tthex.InvalidInput, match="node 99 does not exist"):
        tthex.coarsen(m, nodes=[99])
    with pytest.raises(tthex.InvalidInput, match="nothing to solve"):
        tthex.verify(tthex.generate_box(1, 1, 1))
    for cls in (tthex.InvalidInput, tthex.IoError, tthex.TopologyError, tthex.BackendError):
        assert issubclass(cls, tthex.Error) and issubclass(cls, RuntimeError)


# ---- meshio and VTK ----------------------------------------------------------------

def vtk_read(path):
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    return r.GetOutput()


def test_meshio_round_trip_read_by_vtk(tmp_path):
    meshio = pytest.importorskip("meshio")
    from vtk.util.numpy_support import vtk_to_numpy
    import vtk
    m = graded()
    mm = tthex.to_meshio(m)
    assert [b.type for b in mm.cells] == ["hexahedron"]
    path = tmp_path / "meshio.vtu"
    meshio.write(str(path), mm)
    g = vtk_read(path)
    assert g.GetNumberOfCells() == m.num_cells
    assert {g.GetCellType(i) for i in range(g.GetNumberOfCells())} == {12}
    # VTK's scaled Jacobian of the corners equals tthex's: the corner order is VTK's
    mq = vtk.vtkMeshQuality()
    mq.SetInputData(g)
    mq.SetHexQualityMeasureToScaledJacobian()
    mq.Update()
    sj = vtk_to_numpy(mq.GetOutput().GetCellData().GetArray("Quality"))
    assert np.allclose(sj, tthex.quality(m)["scaled_jacobian"], rtol=0, atol=1e-12)
    # tthex reads meshio's file with its transition elements back
    back = tthex.read(str(path))
    assert np.array_equal(back.hexes, m.hexes) and np.array_equal(back.slots, m.slots)
    assert tthex.verify(back)["passed"]
    # and from_meshio gives the same mesh, node ids included
    again = tthex.from_meshio(meshio.read(str(path)))
    assert np.array_equal(again.slots, m.slots)
    assert np.array_equal(again.node_alive, m.node_alive)
    assert np.array_equal(bits(again.points[again.node_alive]), bits(m.points[m.node_alive]))
    # a tet mesh too
    t = tthex.TetMesh(GOOD_P[:4] * 0 + [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
                      [[0, 1, 2, 3]], materials=[3])
    tm = tthex.from_meshio(tthex.to_meshio(t))
    assert tm.materials.tolist() == [3] and tm.tets.tolist() == [[0, 1, 2, 3]]


def test_from_meshio_refuses_quadratic_and_mixed():
    meshio = pytest.importorskip("meshio")
    p = np.zeros((27, 3))
    with pytest.raises(tthex.InvalidInput, match="hexahedron27"):
        tthex.from_meshio(meshio.Mesh(p, [("hexahedron27", np.arange(27).reshape(1, 27))]))
    with pytest.raises(tthex.InvalidInput, match="mixed"):
        tthex.from_meshio(meshio.Mesh(p, [("hexahedron", [list(range(8))]),
                                          ("tetra", [[0, 1, 2, 3]])]))


# ---- progress and the GIL ------------------------------------------------------------

def test_progress_callback_and_its_errors():
    t = tthex.TetMesh(*kuhn(12))
    seen = []
    h = tthex.dice(t, progress=lambda stage, done: seen.append((stage, done)))
    assert seen and seen[-1] == ("dicing", 1.0)
    assert all(0 <= d <= 1 for _, d in seen)

    def boom(stage, done):
        raise KeyboardInterrupt("stop")
    with pytest.raises(KeyboardInterrupt):
        tthex.smooth(h, iterations=2, progress=boom)
    assert h.check_topology()["ok"]  # the stage finished: the mesh is whole


def kuhn(n):
    """An n^3 grid of cubes, 6 Kuhn tets each, as arrays."""
    g = np.stack(np.meshgrid(*[np.arange(n + 1)] * 3, indexing="ij"), -1).reshape(-1, 3)
    idx = lambda i, j, k: (i * (n + 1) + j) * (n + 1) + k  # noqa: E731
    tets = []
    for i in range(n):
        for j in range(n):
            for k in range(n):
                c = [idx(i + a, j + b, k + d) for a in (0, 1) for b in (0, 1) for d in (0, 1)]
                # the 6 tets around the diagonal 0-7 of the cube
                for a, b in ((4, 6), (6, 2), (2, 3), (3, 1), (1, 5), (5, 4)):
                    tets.append([c[0], c[a], c[b], c[7]])
    tets = np.array(tets)
    p = g.astype(float)
    v = np.einsum("ij,ij->i", np.cross(p[tets[:, 1]] - p[tets[:, 0]], p[tets[:, 2]] - p[tets[:, 0]]),
                  p[tets[:, 3]] - p[tets[:, 0]])
    tets[v < 0] = tets[v < 0][:, [0, 2, 1, 3]]
    return p, tets


def test_long_stages_release_the_gil():
    m = tthex.dice(tthex.TetMesh(*kuhn(14)))
    done = threading.Event()
    worker = threading.Thread(target=lambda: (tthex.smooth(m, iterations=3), done.set()))
    worker.start()
    spins = 0
    while not done.is_set():
        spins += 1
    worker.join()
    assert spins > 10000  # this thread ran while the smoother did
