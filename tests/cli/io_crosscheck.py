#!/usr/bin/python3
"""Cross-checks tthex's .vtu/.msh/.tth I/O with independent readers and
writers: VTK 9 (python3-vtk9) and gmsh (python3-gmsh).

Env: TTHEX = the tthex binary, TTHEX_SRC = repo root. Prints one line per
check and 'N passed, M failed'; exits non-zero on any failure.
"""
import json
import os
import subprocess
import sys
import tempfile

TTHEX = os.environ.get("TTHEX", "tthex")
passed = 0
failed = 0


def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
        print("ok   " + what)
    else:
        failed += 1
        print("FAIL " + what)
    return cond


def convert(src, dst, expect_ok=True):
    r = subprocess.run([TTHEX, "convert", src, dst, "--json"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        if expect_ok:
            print("     tthex convert %s %s: %s" % (src, dst, r.stderr.strip()))
        return None, r.stderr
    return json.loads(r.stdout), r.stderr


def write_grid_tth(path, nx, ny, nz, h):
    """A structured grid in our native format, x fastest, 3 materials."""
    def nid(i, j, k):
        return (k * (ny + 1) + j) * (nx + 1) + i + 1
    lines = ["TTHEX 1", "MATERIALS 3", "1 steel", "2 aluminium", "5"]
    lines.append("NODES %d" % ((nx + 1) * (ny + 1) * (nz + 1)))
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                lines.append("%d %r %r %r" % (nid(i, j, k), i * h, j * h, k * h))
    lines.append("HEXES %d" % (nx * ny * nz))
    mats = []
    e = 0
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                e += 1
                m = (1, 2, 5)[(i + j + k) % 3]
                mats.append(m)
                c = [nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k),
                     nid(i, j + 1, k), nid(i, j, k + 1), nid(i + 1, j, k + 1),
                     nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)]
                lines.append("%d %d %s %s" % (e, m, " ".join(map(str, c)),
                                              " ".join(["0"] * 18)))
    lines.append("END")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return mats


def vtk_read(path):
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def vtk_volumes(grid):
    import vtk
    f = vtk.vtkCellSizeFilter()
    f.SetInputData(grid)
    f.ComputeVertexCountOff()
    f.ComputeLengthOff()
    f.ComputeAreaOff()
    f.ComputeVolumeOn()
    f.Update()
    a = f.GetOutput().GetCellData().GetArray("Volume")
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]


def check_vtu(tmp, nx, ny, nz, h, mats):
    import vtk
    vtu = os.path.join(tmp, "grid.vtu")
    s, _ = convert(os.path.join(tmp, "grid.tth"), vtu)
    if not check(s is not None, "convert grid.tth -> grid.vtu"):
        return
    g = vtk_read(vtu)
    n = nx * ny * nz
    check(g.GetNumberOfCells() == n, "VTK reads %d cells" % n)
    check(g.GetNumberOfPoints() == (nx + 1) * (ny + 1) * (nz + 1), "VTK point count")
    check(all(g.GetCellType(i) == vtk.VTK_HEXAHEDRON for i in range(n)),
          "VTK: all cells VTK_HEXAHEDRON")
    vols = vtk_volumes(g)
    check(all(abs(v - h ** 3) < 1e-12 for v in vols),
          "vtkCellSizeFilter: every hex volume = h^3 (min %g max %g)" % (min(vols), max(vols)))
    q = vtk.vtkMeshQuality()
    q.SetInputData(g)
    q.SetHexQualityMeasureToVolume()
    q.Update()
    qa = q.GetOutput().GetCellData().GetArray("Quality")
    check(all(abs(qa.GetValue(i) - h ** 3) < 1e-12 for i in range(n)),
          "vtkMeshQuality: hex volume = h^3 (positive orientation)")
    ma = g.GetCellData().GetArray("material")
    check(ma is not None and [int(ma.GetValue(i)) for i in range(n)] == mats,
          "VTK: cell data 'material' matches")
    ids = g.GetPointData().GetArray("node_id")
    check(ids is not None and all(ids.GetValue(i) == i + 1 for i in range(g.GetNumberOfPoints())),
          "VTK: point data 'node_id' = the file's ids 1..n")

    # VTK writes the grid in its own encodings; tthex must read each back
    modes = [("ascii", lambda w: w.SetDataModeToAscii()),
             ("binary", lambda w: w.SetDataModeToBinary()),
             ("appended-base64", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOn())),
             ("appended-raw", lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff()))]
    for name, setup in modes:
        for header in ("UInt32", "UInt64"):
            for compress in (False, True):
                w = vtk.vtkXMLUnstructuredGridWriter()
                w.SetInputData(g)
                setup(w)
                if header == "UInt64":
                    w.SetHeaderTypeToUInt64()
                else:
                    w.SetHeaderTypeToUInt32()
                if compress:
                    w.SetCompressorTypeToZLib()
                else:
                    w.SetCompressorTypeToNone()
                tag = "%s-%s%s" % (name, header, "-zlib" if compress else "")
                src = os.path.join(tmp, "vtk-%s.vtu" % tag)
                w.SetFileName(src)
                w.Write()
                s, err = convert(src, os.path.join(tmp, "vtk-%s.tth" % tag),
                                 expect_ok=not compress)
                if s is None and compress and "zlib" in err:
                    print("skip VTK %s: this tthex build has no zlib" % tag)
                    continue
                check(s is not None and s["cells"] == n and s["kind"] == "hexes"
                      and s["nodes"] == g.GetNumberOfPoints(),
                      "tthex reads VTK-written %s (%s cells)" % (tag, s and s["cells"]))
    # node ids and materials survive VTK's binary writer
    back = os.path.join(tmp, "vtk-back.vtu")
    s, _ = convert(os.path.join(tmp, "vtk-appended-raw-UInt64.tth"), back)
    if s:
        g2 = vtk_read(back)
        m2 = g2.GetCellData().GetArray("material")
        check([int(m2.GetValue(i)) for i in range(n)] == mats,
              "materials survive VTK binary -> tth -> vtu")


def gmsh_hex_volumes(gmsh):
    """Per-element volume of the 8-node hexes via gmsh's own Jacobians."""
    loc, w = gmsh.model.mesh.getIntegrationPoints(5, "Gauss2")
    _, dets, _ = gmsh.model.mesh.getJacobians(5, loc)
    k = len(w)
    return [sum(dets[e * k + i] * w[i] for i in range(k)) for e in range(len(dets) // k)]


def check_msh(tmp, nx, ny, nz, h, mats):
    import gmsh
    msh = os.path.join(tmp, "grid.msh")
    s, _ = convert(os.path.join(tmp, "grid.tth"), msh)
    if not check(s is not None, "convert grid.tth -> grid.msh"):
        return
    n = nx * ny * nz
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.open(msh)
    tags, _, _ = gmsh.model.mesh.getNodes()
    check(len(tags) == (nx + 1) * (ny + 1) * (nz + 1), "gmsh node count")
    types, etags, _ = gmsh.model.mesh.getElements(3)
    check(list(types) == [5], "gmsh: only type 5 (8-node hex) elements")
    all_tags = sorted(int(t) for b in etags for t in b)
    check(all_tags == list(range(1, n + 1)), "gmsh: element tags 1..%d" % n)
    vols = gmsh_hex_volumes(gmsh)
    check(len(vols) == n and all(abs(v - h ** 3) < 1e-12 for v in vols),
          "gmsh Jacobians: every hex volume = h^3")
    by_elem = {}
    names = {}
    for dim, ent in gmsh.model.getEntities(3):
        phys = gmsh.model.getPhysicalGroupsForEntity(dim, ent)
        _, et, _ = gmsh.model.mesh.getElements(dim, ent)
        for t in (int(x) for b in et for x in b):
            by_elem[t] = int(phys[0]) if len(phys) else None
        for p in phys:
            names[int(p)] = gmsh.model.getPhysicalName(3, int(p))
    check([by_elem.get(i + 1) for i in range(n)] == mats,
          "gmsh: physical group of every element = material")
    check(names == {1: "steel", 2: "aluminium", 5: "material_5"},
          "gmsh: physical names %s" % names)
    gmsh.finalize()


def check_gmsh_structured(tmp):
    """gmsh writes a transfinite, recombined box; tthex reads it and back."""
    import gmsh
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("box")
    gmsh.model.occ.addBox(0, 0, 0, 1, 2, 3)
    gmsh.model.occ.synchronize()
    counts = {}
    for dim, c in gmsh.model.getEntities(1):
        b = gmsh.model.getBoundingBox(dim, c)
        ext = max(b[3] - b[0], b[4] - b[1], b[5] - b[2])
        k = int(round(ext * 4))  # 4 elements per unit
        gmsh.model.mesh.setTransfiniteCurve(c, k + 1)
        counts[c] = k
    for dim, s in gmsh.model.getEntities(2):
        gmsh.model.mesh.setTransfiniteSurface(s)
        gmsh.model.mesh.setRecombine(2, s)
    gmsh.model.mesh.setTransfiniteVolume(1)
    gmsh.model.mesh.generate(3)
    gmsh.model.addPhysicalGroup(3, [1], 7)
    gmsh.model.setPhysicalName(3, 7, "box body")
    expect_hexes = 4 * 8 * 12
    expect_nodes = 5 * 9 * 13
    results = {}
    for ver in (4.1, 2.2):
        # 4.1: boundary quads and lines too (tthex skips them); 2.2 with
        # SaveAll would drop the physical tags, so only the physical volume
        gmsh.option.setNumber("Mesh.SaveAll", 1 if ver == 4.1 else 0)
        gmsh.option.setNumber("Mesh.MshFileVersion", ver)
        p = os.path.join(tmp, "box%s.msh" % str(ver).replace(".", ""))
        gmsh.write(p)
        results[ver] = p
    gmsh.finalize()
    for ver, p in results.items():
        tth = p[:-4] + ".tth"
        s, _ = convert(p, tth)
        check(s is not None and s["cells"] == expect_hexes and s["nodes"] == expect_nodes,
              "tthex reads gmsh %s transfinite box: %s hexes, %s nodes"
              % (ver, s and s["cells"], s and s["nodes"]))
        if s is None:
            continue
        with open(tth) as f:
            text = f.read()
        check("7 box body" in text, "gmsh %s physical name kept in .tth" % ver)
        back = p[:-4] + "-back.msh"
        s2, _ = convert(tth, back)
        if not check(s2 is not None, "convert %s -> .msh" % os.path.basename(tth)):
            continue
        gmsh.initialize()
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(back)
        types, etags, _ = gmsh.model.mesh.getElements(3)
        vols = gmsh_hex_volumes(gmsh)
        check(list(types) == [5] and len(etags[0]) == expect_hexes,
              "gmsh re-reads %s hexes from tthex's .msh" % expect_hexes)
        check(abs(sum(vols) - 6.0) < 1e-9 and min(vols) > 0,
              "gmsh: total volume 6 (%.12g), all positive" % sum(vols))
        groups = gmsh.model.getPhysicalGroups(3)
        check(groups == [(3, 7)] and gmsh.model.getPhysicalName(3, 7) == "box body",
              "gmsh: physical volume 7 'box body' round-trips")
        gmsh.finalize()


def check_tets(tmp):
    """gmsh tetrahedralizes a box; tthex converts to .vtu; VTK checks."""
    import gmsh
    import vtk
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.occ.addBox(0, 0, 0, 1, 1, 2)
    gmsh.model.occ.synchronize()
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.3)
    gmsh.model.mesh.generate(3)
    gmsh.model.addPhysicalGroup(3, [1], 3)
    types, etags, _ = gmsh.model.mesh.getElements(3)
    ntets = len(etags[list(types).index(4)])
    p = os.path.join(tmp, "tets.msh")
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.write(p)
    gmsh.finalize()
    vtu = os.path.join(tmp, "tets.vtu")
    s, _ = convert(p, vtu)
    check(s is not None and s["kind"] == "tets" and s["cells"] == ntets,
          "tthex reads gmsh's %d tets" % ntets)
    if s is None:
        return
    g = vtk_read(vtu)
    check(g.GetNumberOfCells() == ntets and
          all(g.GetCellType(i) == vtk.VTK_TETRA for i in range(ntets)),
          "VTK: %d VTK_TETRA cells" % ntets)
    vols = vtk_volumes(g)
    check(abs(sum(vols) - 2.0) < 1e-9 and min(vols) > 0,
          "VTK: tet volumes positive, total 2 (%.12g)" % sum(vols))
    m = g.GetCellData().GetArray("material")
    check(m is not None and all(m.GetValue(i) == 3 for i in range(ntets)),
          "VTK: tet material = physical group 3")


def check_refusals(tmp):
    bad = os.path.join(tmp, "bad.msh")
    with open(bad, "w") as f:
        f.write("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 1 2\n3 1 0 2\n1\n2\n0 0 0\n")
    r = subprocess.run([TTHEX, "convert", bad, os.path.join(tmp, "out.tth")],
                       capture_output=True, text=True)
    check(r.returncode != 0 and bad in r.stderr and "line" in r.stderr,
          "truncated .msh refused with file and line: %s" % r.stderr.strip())
    check(not os.path.exists(os.path.join(tmp, "out.tth")), "no output after a failed read")
    r = subprocess.run([TTHEX, "convert", os.path.join(tmp, "grid.tth"),
                        os.path.join(tmp, "no", "such", "dir.msh")],
                       capture_output=True, text=True)
    check(r.returncode == 1 and "does not exist" in r.stderr,
          "write into a missing folder is refused before reading (exit 1)")


def main():
    nx, ny, nz, h = 4, 3, 2, 0.25
    with tempfile.TemporaryDirectory(prefix="tthex_io_") as tmp:
        mats = write_grid_tth(os.path.join(tmp, "grid.tth"), nx, ny, nz, h)
        for f in (check_vtu, check_msh):
            try:
                f(tmp, nx, ny, nz, h, mats)
            except Exception as e:  # a crash of a check is a failure
                check(False, "%s raised %r" % (f.__name__, e))
        for f in (check_gmsh_structured, check_tets, check_refusals):
            try:
                f(tmp)
            except Exception as e:
                check(False, "%s raised %r" % (f.__name__, e))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
