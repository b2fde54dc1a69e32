#!/usr/bin/python3
"""The smoother's objective optimised over all nodes at once (L-BFGS), as a
check on the node-by-node sweeps (docs/performance.md, "How far the sweeps can
go"): per hex phi(S), S the soft-min (beta 60) of its 8 corner scaled
Jacobians, phi(S) = S - exp(-30 (S - 0.35)) / 30, as hexmesh/smooth/ computes
it; every boundary node fixed; a step is kept only if no corner falls below
the mesh's smallest at the start (the sweeps' keep-the-worst rule). Prints the
min / mean of the hexes' smallest corner scaled Jacobian every 5 iterations.

usage: bench/smooth_global_lbfgs.py DICED.vtu ITERATIONS
  (DICED.vtu: `tthex smooth X.tth -o DICED.vtu --iterations 0 --polish 0
  --joint 0`, the diced mesh unsmoothed)
"""
import sys
import time

import meshio
import numpy as np

m = meshio.read(sys.argv[1])
X0 = m.points.astype(float)
H = m.cells[0].data.astype(np.int64)
NB = np.array([(1, 3, 4), (2, 0, 5), (3, 1, 6), (0, 2, 7), (7, 5, 0), (4, 6, 1),
               (5, 7, 2), (6, 4, 3)])
beta, k, s0 = 60.0, 30.0, 0.35
# boundary nodes: faces used once
F = np.array([(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)])
faces = np.sort(H[:, F].reshape(-1, 4), axis=1)
u, cnt = np.unique(faces, axis=0, return_counts=True)
bnd = np.unique(u[cnt == 1])
free = np.ones(len(X0), bool)
free[bnd] = False
print("hexes", len(H), "nodes", len(X0), "free", free.sum())


def corners(X):
    P = X[H]  # h,8,3
    a = [P[:, NB[:, i], :] - P for i in range(3)]  # each h,8,3
    return P, a


def evaluate(X, grad=True):
    P, (a0, a1, a2) = corners(X)
    c12 = np.cross(a1, a2); c20 = np.cross(a2, a0); c01 = np.cross(a0, a1)
    det = np.einsum('hci,hci->hc', a0, c12)
    n0 = np.linalg.norm(a0, axis=2); n1 = np.linalg.norm(a1, axis=2); n2 = np.linalg.norm(a2, axis=2)
    nn = n0 * n1 * n2
    sj = det / nn
    w = np.exp(-beta * sj)
    s = w.sum(1)
    S = -np.log(s) / beta
    ex = np.exp(-k * (S - s0))
    f = (S - ex / k).sum()
    if not grad:
        return f, sj
    dph = (1 + ex) / s  # dphi/dS * dS/dw... dS/dsj_c = w_c/s
    coef = (dph[:, None] * w)  # h,8 : dphi/dsj_c
    g0 = c12 / nn[..., None] - sj[..., None] * a0 / (n0**2)[..., None]
    g1 = c20 / nn[..., None] - sj[..., None] * a1 / (n1**2)[..., None]
    g2 = c01 / nn[..., None] - sj[..., None] * a2 / (n2**2)[..., None]
    G = np.zeros_like(X)
    # a_i = P[nb_i] - P[c]
    for gi, i in ((g0, 0), (g1, 1), (g2, 2)):
        t = coef[..., None] * gi
        np.add.at(G, H[:, NB[:, i]].ravel(), t.reshape(-1, 3))
        np.add.at(G, H.ravel(), -t.reshape(-1, 3))
    G[~free] = 0
    return f, sj, G


f, sj, G = evaluate(X0)
floor = sj.min()
print("start min %.4f mean %.4f" % (sj.min(1).min(), sj.min(1).mean()))
X = X0.copy()
mem = []
evals = 1
t0 = time.time()
gprev = None
for it in range(int(sys.argv[2])):
    # two-loop recursion (maximise f: minimise -f)
    q = -G.ravel().copy()
    al = []
    for s_, y_ in reversed(mem):
        rho = 1 / y_.dot(s_)
        a = rho * s_.dot(q); al.append(a); q -= a * y_
    if mem:
        s_, y_ = mem[-1]
        q *= s_.dot(y_) / y_.dot(y_)
    else:
        q *= 1e-3 / max(np.abs(q).max(), 1e-30) * np.linalg.norm(X0.max(0) - X0.min(0)) * 1e-2
    for (s_, y_), a in zip(mem, reversed(al)):
        rho = 1 / y_.dot(s_)
        b = rho * y_.dot(q); q += (a - b) * s_
    d = -q.reshape(X.shape)
    t = 1.0
    while True:
        Xn = X + t * d
        fn, sjn, Gn = evaluate(Xn)
        evals += 1
        if sjn.min() >= floor and fn >= f + 1e-4 * t * (G * d).sum():
            break
        t *= 0.5
        if t < 1e-8:
            break
    if t < 1e-8:
        print("line search failed"); break
    mem.append(((Xn - X).ravel(), -(Gn - G).ravel()))
    if len(mem) > 8: mem.pop(0)
    X, f, sj, G = Xn, fn, sjn, Gn
    if it % 5 == 4 or it < 5:
        h = sj.min(1)
        print("it %3d evals %3d t %.3g min %.4f mean %.5f  %.1fs" % (it + 1, evals, t, h.min(), h.mean(), time.time() - t0))
