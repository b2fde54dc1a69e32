#!/usr/bin/python3
"""Writes an organic solid: an icosahedron split K times onto the unit
sphere, its radius modulated by low-order waves and the result stretched
into an ellipsoid, so that its triangles are near-equilateral and smooth
(no crease, no needle). Issue 14 asked why a public organic solid with a
surface cap of 0.42 ended at a minimum of 0.099; this is the sample made to
see whether the default smoothing reaches the cap of a good organic surface
(docs/performance.md).

    bench/organic_solid.py OUT.off [K]   (K = 4: 5,120 triangles)
"""
import math
import sys


def icosphere(k):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9),
         (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2),
         (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    unit = lambda p: tuple(c / math.sqrt(sum(x * x for x in p)) for c in p)
    v = [unit(p) for p in v]
    for _ in range(k):
        mid, nf = {}, []

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                v.append(unit([(v[a][i] + v[b][i]) / 2 for i in range(3)]))
                mid[key] = len(v) - 1
            return mid[key]
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f


def radius(p):
    x, y, z = p
    th, ph = math.acos(max(-1.0, min(1.0, z))), math.atan2(y, x)
    return (1 + 0.25 * math.sin(3 * th) * math.cos(2 * ph)
            + 0.1 * math.cos(5 * ph) * math.sin(th))


def main():
    out, k = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 4
    v, f = icosphere(k)
    w = [tuple(c * radius(p) * s for c, s in zip(p, (1.6, 1.0, 0.8))) for p in v]
    with open(out, "w") as o:
        o.write("OFF\n%d %d 0\n" % (len(w), len(f)))
        for p in w:
            o.write("%.12g %.12g %.12g\n" % p)
        for a, b, c in f:
            o.write("3 %d %d %d\n" % (a, b, c))


if __name__ == "__main__":
    main()
