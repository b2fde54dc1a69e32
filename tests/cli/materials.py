#!/usr/bin/env python3
"""Materials agree across formats (docs/formats.md).

gmsh writes one mesh of two materials over four elementary volumes
(physical volume 1 = entities 1, 2; physical volume 2 = entities 3, 4) as
.msh (4.1 and 2.2), .unv, .inp, .vtk and Medit .mesh (with
Mesh.SaveElementTagType=2, physical tags; by default gmsh's .mesh carries
the elementary tags, which tthex reads as they are: 4 materials). Every
reader must report the same material for every tet, tet by tet (matched by
their corners' coordinates), through `tthex convert X out.vtu`.

And material 0 survives .msh: tthex writes it as physical tag 2147483647,
which gmsh keeps when it saves the file again (tag 0 it does not).
"""
import os
import subprocess
import sys
import tempfile

import gmsh
import vtk

TTHEX = os.environ.get("TTHEX", "tthex")
PASS = FAIL = 0


def check(cond, what):
    global PASS, FAIL
    if cond:
        PASS += 1
        print("ok   " + what)
    else:
        FAIL += 1
        print("FAIL " + what)
    return cond


def tthex(*args):
    r = subprocess.run([TTHEX] + list(args), capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def tets_of_vtu(path):
    """{sorted corner coordinates: material} of a tet .vtu."""
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    mat = g.GetCellData().GetArray("material")
    out = {}
    for c in range(g.GetNumberOfCells()):
        cell = g.GetCell(c)
        key = tuple(sorted(tuple(round(x, 9) for x in cell.GetPoints().GetPoint(k))
                           for k in range(4)))
        out[key] = int(mat.GetValue(c))
    return out


def write_model(tmp):
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("four")
    occ = gmsh.model.occ
    for i in range(4):
        occ.addBox(i, 0, 0, 1, 1, 1, i + 1)
    occ.fragment([(3, 1)], [(3, 2), (3, 3), (3, 4)])
    occ.synchronize()
    vols = sorted(t for d, t in gmsh.model.getEntities(3))
    check(len(vols) == 4, "gmsh: four elementary volumes")
    # by position: the two at x < 2 are material 1
    left = [t for t in vols if gmsh.model.occ.getCenterOfMass(3, t)[0] < 2]
    right = [t for t in vols if t not in left]
    gmsh.model.addPhysicalGroup(3, left, 1)
    gmsh.model.addPhysicalGroup(3, right, 2)
    gmsh.option.setNumber("Mesh.CharacteristicLengthMax", 0.5)
    gmsh.model.mesh.generate(3)
    files = {}
    for name, opts in [("m41.msh", {"Mesh.MshFileVersion": 4.1}),
                       ("m22.msh", {"Mesh.MshFileVersion": 2.2}),
                       ("m.unv", {}), ("m.inp", {}), ("m.vtk", {}),
                       ("m.mesh", {"Mesh.SaveElementTagType": 2}),
                       ("elementary.mesh", {"Mesh.SaveElementTagType": 1})]:
        for k, v in opts.items():
            gmsh.option.setNumber(k, v)
        p = os.path.join(tmp, name)
        gmsh.write(p)
        files[name] = p
    gmsh.finalize()
    return files


def main():
    with tempfile.TemporaryDirectory() as tmp:
        files = write_model(tmp)
        got = {}
        for name, p in files.items():
            out = os.path.join(tmp, name + ".vtu")
            rc, msg = tthex("convert", p, out)
            if check(rc == 0, "tthex convert %s" % name):
                got[name] = tets_of_vtu(out)
            else:
                print(msg)
        ref = got.get("m41.msh")
        if not check(ref is not None and len(ref) > 50, ".msh 4.1: the reference"):
            sys.exit(1)
        check(sorted(set(ref.values())) == [1, 2], ".msh 4.1: materials 1 and 2 (%s)"
              % sorted(set(ref.values())))
        for name in ["m22.msh", "m.unv", "m.inp", "m.vtk", "m.mesh"]:
            g = got.get(name)
            if g is None:
                continue
            same_tets = set(g) == set(ref)
            check(same_tets, "%s: the same %d tets" % (name, len(ref)))
            bad = [k for k in ref if g.get(k) != ref[k]]
            check(same_tets and not bad, "%s: the same material for every tet (%d differ)"
                  % (name, len(bad)))
        e = got.get("elementary.mesh")
        if e is not None:
            check(len(set(e.values())) == 4,
                  "gmsh's default .mesh (elementary tags): 4 materials, as the file says")

        # material 0 through .msh and gmsh's re-save
        box = os.path.join(tmp, "box.tth")
        tthex("generate", "box", "--n", "2,1,1", "-o", box)
        t = open(box).read().split("\n")
        i = t.index("HEXES 2")
        t[i + 2] = t[i + 2].replace("2 0 ", "2 3 ", 1)
        j = t.index("MATERIALS 1")
        t[j:j + 2] = ["MATERIALS 2", "0 steel", "3 alu"]
        open(box, "w").write("\n".join(t))
        msh = os.path.join(tmp, "box.msh")
        rc, msg = tthex("convert", box, msh)
        check(rc == 0, "convert materials 0 and 3 to .msh " + msg.strip())
        text = open(msh).read()
        check('3 2147483647 "steel"' in text and " 0 \"" not in text,
              ".msh: material 0 is physical tag 2147483647, never 0")
        for fmt in ["msh41", "msh22"]:
            resaved = os.path.join(tmp, "box_%s.msh" % fmt)
            r = subprocess.run(["gmsh", msh, "-save", "-format", fmt, "-o", resaved],
                               capture_output=True, text=True)
            check(r.returncode == 0 and os.path.exists(resaved), "gmsh -save -format " + fmt)
            back = os.path.join(tmp, "back_%s.tth" % fmt)
            rc, msg = tthex("convert", resaved, back)
            b = open(back).read() if rc == 0 else ""
            check("MATERIALS 2\n0 steel\n3 alu\n" in b,
                  "gmsh %s re-save: materials 0 (steel) and 3 (alu) come back" % fmt)
            check(b.split("HEXES")[-1] == open(box).read().split("HEXES")[-1],
                  "gmsh %s re-save: every hex keeps its material" % fmt)
    print("%d passed, %d failed" % (PASS, FAIL))
    sys.exit(1 if FAIL else 0)


if __name__ == "__main__":
    main()
