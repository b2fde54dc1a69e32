#!/usr/bin/python3
"""Upper bound on the smallest scaled Jacobian that smoothing can reach on a
diced tet mesh whose boundary must stay exactly where it is.

usage: bench/surface_bound.py TETS.vtu

Each boundary triangle (v, a, b) of a tet is diced into three quads; the hex
at v has its corner at v and its edges along v->m(va), v->m(vb) and
v->m(vc), m() the edge nodes. The corner's scaled Jacobian is
det(u1, u2, u3) for the unit edge directions, at most |u1 x u2| = sin(angle
avb) whatever u3 is. When v is fixed (its boundary faces span three or
more planes) and va, vb are creases (the two triangles at each are not
coplanar), m(va) and m(vb) can at most slide along va and vb, so u1 and u2
are fixed, and no smoothing lifts that hex above sin(angle avb). Planar
and two-plane vertices and non-crease edges are left out (the nodes there
may slide), so the figure is an upper bound, not the optimum.

Prints: bound (the smallest such sine), the count of such corners under
0.2, and the count of boundary triangles.
"""
import collections
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def unit_normal(p, f):
    n = np.cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]])
    return n / np.linalg.norm(n)


def main():
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(sys.argv[1])
    r.Update()
    g = r.GetOutput()
    if g.GetNumberOfCells() == 0:
        sys.exit("surface_bound.py: %s: no cells" % sys.argv[1])
    p = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    conn = vtk_to_numpy(g.GetCells().GetConnectivityArray())
    off = vtk_to_numpy(g.GetCells().GetOffsetsArray())
    if not np.all(np.diff(off) == 4):
        sys.exit("surface_bound.py: %s: not a tet mesh" % sys.argv[1])
    tets = conn.reshape(-1, 4)
    count = collections.Counter()
    for t in tets:
        for f in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)):
            count[tuple(sorted(t[list(f)]))] += 1
    tris = [f for f, c in count.items() if c == 1]
    normals = [unit_normal(p, f) for f in tris]
    at_vertex = collections.defaultdict(list)
    at_edge = collections.defaultdict(list)
    for i, f in enumerate(tris):
        for k in range(3):
            at_vertex[f[k]].append(i)
            at_edge[tuple(sorted((f[k], f[(k + 1) % 3])))].append(i)

    def same_plane(i, j):
        return abs(abs(float(normals[i] @ normals[j])) - 1) < 1e-12

    def planes(faces):
        reps = []
        for i in faces:
            if not any(same_plane(i, r) for r in reps):
                reps.append(i)
        return len(reps)

    def crease(e):
        fs = at_edge[e]
        return len(fs) == 2 and not same_plane(fs[0], fs[1])

    fixed = {v for v, fs in at_vertex.items() if planes(fs) >= 3}
    sines = []
    for f in tris:
        for k in range(3):
            v, a, b = f[k], f[(k + 1) % 3], f[(k + 2) % 3]
            if v not in fixed or not crease(tuple(sorted((v, a)))) or \
                    not crease(tuple(sorted((v, b)))):
                continue
            u, w = p[a] - p[v], p[b] - p[v]
            sines.append(np.linalg.norm(np.cross(u, w)) /
                         (np.linalg.norm(u) * np.linalg.norm(w)))
    s = np.array(sines)
    bound = "%.4f" % s.min() if len(s) else "none (no fixed corner between two creases)"
    print("bound %s corners_under_0.2 %d boundary_triangles %d" %
          (bound, int((s < 0.2).sum()), len(tris)))


if __name__ == "__main__":
    main()
