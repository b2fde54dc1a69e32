#!/usr/bin/python3
"""Numeric check of the 4-to-8-node quad and 8-to-26-node hex 'linear transition'
elements (hierarchical hat-function construction, see transition-element.md).

Run:  /usr/bin/python3 docs/check_transition.py      (needs Debian python3-numpy)
"""
import itertools
import numpy as np

rng = np.random.default_rng(12345)
TOL = 1e-12

# ---------------------------------------------------------------- 1-D pieces
def L(s, sgn):            # linear Lagrange, 1 at s = sgn (+1/-1)
    return 0.5 * (1.0 + sgn * s)
def dL(s, sgn):
    return 0.5 * sgn
def H(s):                 # hat, 1 at s = 0, 0 at s = +-1, kink at 0
    return 1.0 - abs(s)
def dH(s):                # one-sided; at s == 0 we take the +side (measure zero)
    return -1.0 if s >= 0 else 1.0

def f1(s, c):             # 1-D factor for node coordinate c in {-1,0,1}
    return H(s) if c == 0 else L(s, c)
def df1(s, c):
    return dH(s) if c == 0 else dL(s, c)

# ------------------------------------------------------------ 2-D 4..8 quad
Q_CORNER = [(-1, -1), (1, -1), (1, 1), (-1, 1)]            # nodes 0..3
Q_MID = [(0, -1), (1, 0), (0, 1), (-1, 0)]                  # nodes 4..7
Q_MID_ENDS = [(0, 1), (1, 2), (2, 3), (3, 0)]
Q_XY = np.array(Q_CORNER + Q_MID, float)

def quad_shape(p, present):
    """present: bool[4] for midside nodes 4..7. Returns N[8], dN[8,2]
    (absent nodes get N = 0)."""
    r, s = p
    N = np.zeros(8); dN = np.zeros((8, 2))
    for k, (a, b) in enumerate(Q_CORNER + Q_MID):
        N[k] = f1(r, a) * f1(s, b)
        dN[k] = (df1(r, a) * f1(s, b), f1(r, a) * df1(s, b))
    for m in range(4):
        if not present[m]:
            N[4 + m] = 0; dN[4 + m] = 0; continue
        for c in Q_MID_ENDS[m]:
            N[c] -= 0.5 * N[4 + m]; dN[c] -= 0.5 * dN[4 + m]
    return N, dN

# ------------------------------------------------------------ 3-D 8..26 hex
# Corners in Abaqus/CalculiX/VTK C3D8 order.
H_CORNER = [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1),
            (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]
# Edges in Abaqus C3D20 order: nodes 8..19
H_EDGE = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
          (0, 4), (1, 5), (2, 6), (3, 7)]
# Faces in Abaqus face order S1..S6: nodes 20..25
H_FACE = [(0, 1, 2, 3), (4, 7, 6, 5), (0, 4, 5, 1), (1, 5, 6, 2), (2, 6, 7, 3),
          (3, 7, 4, 0)]
def _mid(ids):
    return tuple(int(round(v)) for v in np.mean([H_CORNER[i] for i in ids], 0))
H_XYZ = np.array(H_CORNER + [_mid(e) for e in H_EDGE] + [_mid(f) for f in H_FACE], float)
FACE_EDGES = [[e for e, (a, b) in enumerate(H_EDGE) if a in f and b in f] for f in H_FACE]
assert all(len(fe) == 4 for fe in FACE_EDGES)

def hex_shape(p, pe, pf):
    """pe: bool[12] midedge present, pf: bool[6] midface present.
    Returns N[26], dN[26,3]; absent nodes have N = 0."""
    N = np.zeros(26); dN = np.zeros((26, 3))
    for k, c in enumerate(H_XYZ.astype(int)):
        f = [f1(p[d], c[d]) for d in range(3)]
        g = [df1(p[d], c[d]) for d in range(3)]
        N[k] = f[0] * f[1] * f[2]
        dN[k] = (g[0] * f[1] * f[2], f[0] * g[1] * f[2], f[0] * f[1] * g[2])
    for j in range(6):                       # faces first: N_f = B_f
        if not pf[j]:
            N[20 + j] = 0; dN[20 + j] = 0
    for e in range(12):                      # N_e = B_e - 1/2 sum_{present f ∋ e} N_f
        k = 8 + e
        if not pe[e]:
            N[k] = 0; dN[k] = 0; continue
        for j in range(6):
            if pf[j] and e in FACE_EDGES[j]:
                N[k] -= 0.5 * N[20 + j]; dN[k] -= 0.5 * dN[20 + j]
    for c in range(8):                       # N_c = B_c - 1/2 sum N_e - 1/4 sum N_f
        for e in range(12):
            if pe[e] and c in H_EDGE[e]:
                N[c] -= 0.5 * N[8 + e]; dN[c] -= 0.5 * dN[8 + e]
        for j in range(6):
            if pf[j] and c in H_FACE[j]:
                N[c] -= 0.25 * N[20 + j]; dN[c] -= 0.25 * dN[20 + j]
    return N, dN

def valid_subset_hex(rng, p_edge=0.5, p_face=0.5):
    """random subset; a face node only where its 4 edge nodes are present
    (what a conforming graded mesh produces), plus fully random ones."""
    pe = rng.random(12) < p_edge
    pf = rng.random(6) < p_face
    for j in range(6):
        if pf[j]:
            pe[FACE_EDGES[j]] = True
    return pe, pf

results = []
def check(name, ok):
    results.append((name, bool(ok)))
    print(("PASS " if ok else "FAIL ") + name)

# ---------------------------------------------------------------- quad tests
subsets_q = [np.array(b, bool) for b in itertools.product([0, 1], repeat=4)]
pts2 = rng.uniform(-1, 1, (200, 2))
ok_pu = ok_kd = ok_lin = ok_bil = ok_d = True
for pr in subsets_q:
    act = [0, 1, 2, 3] + [4 + m for m in range(4) if pr[m]]
    for p in pts2:
        N, dN = quad_shape(p, pr)
        ok_pu &= abs(N.sum() - 1) < TOL and np.abs(dN.sum(0)).max() < TOL
        a, b, c, d = rng.normal(size=4)
        u = a + b * Q_XY[:, 0] + c * Q_XY[:, 1]
        ok_lin &= abs(N @ u - (a + b * p[0] + c * p[1])) < 1e-12
        ok_lin &= np.allclose(dN.T @ u, [b, c], atol=1e-12)
        u2 = u + d * Q_XY[:, 0] * Q_XY[:, 1]
        ok_bil &= abs(N @ u2 - (a + b * p[0] + c * p[1] + d * p[0] * p[1])) < 1e-12
        h = 1e-7                                   # derivative vs finite diff
        for dim in range(2):
            dp = np.zeros(2); dp[dim] = h
            if abs(p[dim]) > 1e-5:
                fd = (quad_shape(p + dp, pr)[0] - quad_shape(p - dp, pr)[0]) / (2 * h)
                ok_d &= np.abs(fd - dN[:, dim]).max() < 1e-6
    for i in act:
        N, _ = quad_shape(Q_XY[i], pr)
        e = np.zeros(8); e[i] = 1
        ok_kd &= np.abs(N[act] - e[act]).max() < TOL
check("quad: partition of unity (N and dN) for all 16 subsets", ok_pu)
check("quad: Kronecker delta at every present node, all subsets", ok_kd)
check("quad: linear field + its gradient reproduced, all subsets", ok_lin)
check("quad: bilinear field reproduced, all subsets", ok_bil)
check("quad: analytic dN matches finite differences", ok_d)

# graded edge: edge s=-1 with midside node 4 -> field must equal the two small
# neighbours' linear interpolation (nodes 0-4 and 4-1)
ok = True
pr = np.array([1, 0, 0, 0], bool)
for _ in range(50):
    u = rng.normal(size=8)
    for r in np.linspace(-1, 1, 41):
        N, _ = quad_shape((r, -1.0), pr)
        if r <= 0: ref = u[0] * (-r) + u[4] * (1 + r)
        else:      ref = u[4] * (1 - r) + u[1] * r
        ok &= abs(N @ u - ref) < 1e-12
check("quad: graded edge is piecewise linear = two small neighbours' edges", ok)

# ---------------------------------------------------------------- hex tests
pts3 = rng.uniform(-1, 1, (60, 3))
subsets_h = [(np.zeros(12, bool), np.zeros(6, bool)), (np.ones(12, bool), np.ones(6, bool))]
subsets_h += [valid_subset_hex(rng) for _ in range(60)]
subsets_h += [(rng.random(12) < .5, rng.random(6) < .5) for _ in range(60)]  # unconstrained
ok_pu = ok_kd = ok_lin = ok_tri = ok_d = ok_trilin_ref = True
for pe, pf in subsets_h:
    act = list(range(8)) + [8 + e for e in range(12) if pe[e]] + [20 + j for j in range(6) if pf[j]]
    for p in pts3:
        N, dN = hex_shape(p, pe, pf)
        ok_pu &= abs(N.sum() - 1) < TOL and np.abs(dN.sum(0)).max() < TOL
        co = rng.normal(size=8)
        X = H_XYZ
        u = co[0] + X @ co[1:4]
        ok_lin &= abs(N @ u - (co[0] + p @ co[1:4])) < 1e-12
        ok_lin &= np.allclose(dN.T @ u, co[1:4], atol=1e-12)
        ut = u + co[4] * X[:, 0] * X[:, 1] + co[5] * X[:, 1] * X[:, 2] + co[6] * X[:, 0] * X[:, 2] \
               + co[7] * X[:, 0] * X[:, 1] * X[:, 2]
        ref = co[0] + p @ co[1:4] + co[4] * p[0] * p[1] + co[5] * p[1] * p[2] \
              + co[6] * p[0] * p[2] + co[7] * p[0] * p[1] * p[2]
        ok_tri &= abs(N @ ut - ref) < 1e-12
        h = 1e-7
        for dim in range(3):
            if abs(p[dim]) > 1e-5:
                dp = np.zeros(3); dp[dim] = h
                fd = (hex_shape(p + dp, pe, pf)[0] - hex_shape(p - dp, pe, pf)[0]) / (2 * h)
                ok_d &= np.abs(fd - dN[:, dim]).max() < 1e-6
    for i in act:
        N, _ = hex_shape(H_XYZ[i], pe, pf)
        e = np.zeros(26); e[i] = 1
        ok_kd &= np.abs(N[act] - e[act]).max() < TOL
    # with no optional node the element must be the plain trilinear hex
N0, _ = hex_shape(np.array([.3, -.2, .7]), np.zeros(12, bool), np.zeros(6, bool))
ok_trilin_ref = np.allclose(N0[:8], [np.prod([L(v, c) for v, c in zip([.3, -.2, .7], cc)]) for cc in H_CORNER])
check("hex: partition of unity (N and dN), 122 subsets incl. arbitrary ones", ok_pu)
check("hex: Kronecker delta at every present node", ok_kd)
check("hex: linear field + gradient reproduced exactly, any subset", ok_lin)
check("hex: full trilinear field reproduced exactly, any subset", ok_tri)
check("hex: analytic dN matches finite differences", ok_d)
check("hex: no optional nodes -> standard 8-node trilinear functions", ok_trilin_ref)

# graded edge in 3-D: edge 0 (nodes 0-1, eta=zeta=-1) with its midedge node
ok = True
for pe, pf in subsets_h:
    if not pe[0]: continue
    u = rng.normal(size=26)
    for r in np.linspace(-1, 1, 41):
        N, _ = hex_shape(np.array([r, -1., -1.]), pe, pf)
        ref = u[0] * (-r) + u[8] * (1 + r) if r <= 0 else u[8] * (1 - r) + u[1] * r
        ok &= abs(N @ u - ref) < 1e-12
check("hex: graded edge piecewise linear = two small neighbours' edges", ok)

# graded face, 4:1 (face S1, zeta=-1, 4 midedges + midface present): face field must
# be the bilinear interpolation of the 9 face nodes on each quarter (= 4 small hexes)
def bil9(r, s, U):          # U[i][j] on grid {-1,0,1}^2
    i = 0 if r <= 0 else 1; j = 0 if s <= 0 else 1
    r0, s0 = -1 + i, -1 + j
    a, b = r - r0, s - s0
    return (U[i][j] * (1 - a) * (1 - b) + U[i + 1][j] * a * (1 - b) +
            U[i][j + 1] * (1 - a) * b + U[i + 1][j + 1] * a * b)
def node_at(x):
    return int(np.where(np.all(np.abs(H_XYZ - x) < 1e-12, 1))[0][0])
ok = True
pe = np.zeros(12, bool); pe[FACE_EDGES[0]] = True
pf = np.zeros(6, bool); pf[0] = True
for extra in range(20):
    pe2 = pe | (rng.random(12) < .5); pf2 = pf | (rng.random(6) < .3)
    for j in range(6):
        if pf2[j]: pe2[FACE_EDGES[j]] = True
    u = rng.normal(size=26)
    U = [[u[node_at((a, b, -1))] for b in (-1, 0, 1)] for a in (-1, 0, 1)]
    for r, s in rng.uniform(-1, 1, (40, 2)):
        N, _ = hex_shape(np.array([r, s, -1.]), pe2, pf2)
        ok &= abs(N @ u - bil9(r, s, U)) < 1e-12
check("hex: 4:1 graded face = bilinear on each quarter (4 small neighbours)", ok)

# graded face, 2:1 (face S3, eta=-1, split by xi=0: midedges of edges 0 and 4 only)
ok = True
pe = np.zeros(12, bool); pe[[0, 4]] = True; pf = np.zeros(6, bool)
for _ in range(20):
    u = rng.normal(size=26)
    for r, t in rng.uniform(-1, 1, (40, 2)):
        N, _ = hex_shape(np.array([r, -1., t]), pe, pf)
        if r <= 0: ids = [(-1, -1, -1), (0, -1, -1), (-1, -1, 1), (0, -1, 1)]; a = r + 1
        else:      ids = [(0, -1, -1), (1, -1, -1), (0, -1, 1), (1, -1, 1)]; a = r
        b = (t + 1) / 2
        v = [u[node_at(x)] for x in ids]
        ref = v[0] * (1 - a) * (1 - b) + v[1] * a * (1 - b) + v[2] * (1 - a) * b + v[3] * a * b
        ok &= abs(N @ u - ref) < 1e-12
check("hex: 2:1 graded face = bilinear on each half (2 small neighbours)", ok)

# ------------------------------------------------ quadrature: per-octant Gauss
g = np.array([-1, 1]) / np.sqrt(3)
def gauss_cells(splits):
    """2x2x2 Gauss points per sub-cell; splits[d] True -> split [-1,1] at 0."""
    pts, w = [], []
    ivs = [[(-1, 0), (0, 1)] if s else [(-1, 1)] for s in splits]
    for cell in itertools.product(*ivs):
        for q in itertools.product(g, repeat=3):
            x = [0.5 * (lo + hi) + 0.5 * (hi - lo) * qq for (lo, hi), qq in zip(cell, q)]
            pts.append(x); w.append(np.prod([0.5 * (hi - lo) for lo, hi in cell]))
    return np.array(pts), np.array(w)

def laplace_K(pe, pf, X, splits):
    P, W = gauss_cells(splits)
    K = np.zeros((26, 26)); vol = 0; intN = np.zeros(26)
    for p, w in zip(P, W):
        N, dN = hex_shape(p, pe, pf)
        J = dN.T @ X                        # dx/dxi (3x3)
        dJ = np.linalg.det(J)
        B = np.linalg.solve(J, dN.T)        # dN/dx (3 x 26)
        K += w * dJ * B.T @ B; vol += w * dJ; intN += w * dJ * N
    return K, vol, intN

# distorted physical element: random perturbation of a unit cube, mid nodes at
# the interpolated positions (straight-edged; graded mesh keeps them there)
pe_all, pf_all = np.ones(12, bool), np.ones(6, bool)
Xc = (H_XYZ[:8] + 1) / 2 + rng.uniform(-.12, .12, (8, 3))
X = np.array([hex_shape(p, np.zeros(12, bool), np.zeros(6, bool))[0][:8] @ Xc for p in H_XYZ])

# reference: 8 small trilinear hexes on the 27-node lattice, centre node tied by
# the element's own interpolation  -> must equal the 26-node element stiffness
lat = list(itertools.product([-1, 0, 1], repeat=3))
lat_id = {c: i for i, c in enumerate(lat)}
def N8(p):
    return np.array([np.prod([L(p[d], c[d]) for d in range(3)]) for c in H_CORNER])
def dN8(p):
    return np.array([[dL(p[0], c[0]) * L(p[1], c[1]) * L(p[2], c[2]),
                      L(p[0], c[0]) * dL(p[1], c[1]) * L(p[2], c[2]),
                      L(p[0], c[0]) * L(p[1], c[1]) * dL(p[2], c[2])] for c in H_CORNER])
Xlat = np.array([hex_shape(np.array(c, float), pe_all, pf_all)[0] @ X for c in lat])
K27 = np.zeros((27, 27))
for ox, oy, oz in itertools.product([-1, 0], repeat=3):
    ids = [lat_id[(ox + (c[0] + 1) // 2, oy + (c[1] + 1) // 2, oz + (c[2] + 1) // 2)] for c in H_CORNER]
    Xe = Xlat[ids]
    for q in itertools.product(g, repeat=3):
        J = dN8(np.array(q)).T @ Xe
        B = np.linalg.solve(J, dN8(np.array(q)).T)
        K27[np.ix_(ids, ids)] += np.linalg.det(J) * B.T @ B
T = np.zeros((27, 26))
for i, c in enumerate(lat):
    T[i] = hex_shape(np.array(c, float), pe_all, pf_all)[0]
K26, vol26, intN = laplace_K(pe_all, pf_all, X, [True] * 3)
check("hex: 26-node K (per-octant 2x2x2 Gauss) == 8 trilinear sub-hexes with centre tied",
      np.abs(K26 - T.T @ K27 @ T).max() < 1e-10 * np.abs(K26).max())
# same equivalence for arbitrary subsets: absent lattice nodes (centre, missing
# midedge / midface nodes) are tied by the element's own interpolation
ok = True
for pe, pf in subsets_h[2:40]:
    Ts = np.zeros((27, 26))
    for i, c in enumerate(lat):
        Ts[i] = hex_shape(np.array(c, float), pe, pf)[0]
    Ks, _, _ = laplace_K(pe, pf, X, [True] * 3)
    ok &= np.abs(Ks - Ts.T @ K27 @ Ts).max() < 1e-10 * np.abs(Ks).max()
check("hex: any subset == 8 trilinear sub-hexes + absent nodes tied (exact export route)", ok)
# rigid-body / constant-field null space, and rank (26 dofs, 1 constant mode)
ev = np.linalg.eigvalsh(K26)
check("hex: Laplace K26 has exactly one zero eigenvalue (no spurious modes)",
      (np.abs(ev) < 1e-10 * ev.max()).sum() == 1)
# whole-element 2x2x2 Gauss is NOT enough (kinks at xi=0 etc.)
K1, vol1, intN1 = laplace_K(pe_all, pf_all, X, [False] * 3)
ev1 = np.linalg.eigvalsh(K1)
print("   info: zero eigenvalues with ONE 2x2x2 rule over whole element:",
      int((np.abs(ev1) < 1e-10 * ev1.max()).sum()),
      "; |intN(one rule) - intN(octants)|max =", float(np.abs(intN1 - intN).max()))
check("hex: single 2x2x2 rule over the whole element gives wrong integrals (gotcha)",
      np.abs(intN1 - intN).max() > 1e-3)
check("hex: sum of integrated N == element volume", abs(intN.sum() - vol26) < 1e-12)

# patch test in the distorted element: linear u(x) -> K u consistent with
# boundary flux only: here just check gradient exactness at Gauss points
ok = True
P, W = gauss_cells([True] * 3)
for pe, pf in subsets_h[:40]:
    Xs = np.array([hex_shape(p, np.zeros(12, bool), np.zeros(6, bool))[0][:8] @ Xc for p in H_XYZ])
    a = rng.normal(size=4)
    u = a[0] + Xs @ a[1:]
    for p in P:
        N, dN = hex_shape(p, pe, pf)
        J = dN.T @ Xs
        ok &= np.allclose(np.linalg.solve(J, dN.T @ u), a[1:], atol=1e-10)
check("hex: isoparametric distorted element: physical linear field has exact gradient", ok)

nf = sum(1 for _, o in results if not o)
print(f"{len(results) - nf} passed, {nf} failed")
raise SystemExit(1 if nf else 0)
