#!/usr/bin/python3
"""How much of a diced (TTH) mesh coarsening can remove at all: which nodes'
neighbourhoods admit any valid merge, by the node's kind in the dicing.

usage: bench/coarsen_bound.py DICED.tth [SAMPLE]   (TTHEX=build/tthex)

dice() makes 4 hexes per tet, hex 4t+k at the tet's vertex k: corner 0 is
the tet vertex, 1, 3, 4 edge midpoints, 2, 5, 7 face centroids, 6 the
tet's centre (hexmesh/dice.cpp). Each node is classed by the corner it
takes. A sample of nodes (SAMPLE, default 3000, seed 1) is drawn so that no
two are within 3 cell rings of each other: a merge at one changes only the
cells around its ring-1 nodes, so each attempt sees the input's own
neighbourhood. The sample is coarsened once (tthex coarsen --nodes, one
pass) with --n 8 (a 2x2x2 block, else a 2x2 block, else a pair), under
  valid:  --min-quality 0 --no-repair  (any merge that inverts nothing)
  floor:  the default floor, --no-repair
  repair: the default floor, with repair smoothing
and per kind it prints the share of nodes with a merge, the hexes a merge
there removes on average (k - 1 for k cells), and the top refusals. The
bound is sum over kinds of (nodes of the kind) x (hexes removed per node)
/ hexes: what one pass could remove if every node merged as in the sample
(merges at neighbouring nodes take the same cells, so a pass removes
less). The vertex bound (vertex_bound()): a pair's shared face is a tet
face (the hexes at vertex a of two tets: the shift moves a to the midpoint
of their edges a-d, and a hangs there after) or inside a tet (below:
always a wedge), so every merge moves a tet vertex, once. For the pairs refused by
the wedge test it counts how many are
the two hexes of one tet (the two hexes at a and b of tet abcd share the
face (m_ab, f_abc, f_abd, centre); the shift puts f_abc at the midpoint of
m_ac and m_bc, which flattens the corner at f_abc of the tet's hex at c).
"""
import collections
import json
import os
import random
import subprocess
import sys
import tempfile

KIND = {0: "vertex", 1: "edge", 3: "edge", 4: "edge", 2: "face", 5: "face",
        7: "face", 6: "centre"}
FACES = ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6),
         (0, 4, 7, 3), (1, 2, 6, 5))


def read_tth(path):
    hexes = []
    with open(path) as f:
        for line in f:
            if line.startswith("HEXES"):
                break
        for line in f:
            if line.startswith("END"):
                break
            w = line.split()
            hexes.append([int(x) for x in w[2:10]])
    return hexes


def sample(hexes, n_nodes, want):
    cells_of = collections.defaultdict(list)
    for c, q in enumerate(hexes):
        for v in q:
            cells_of[v].append(c)
    order = sorted(cells_of)
    random.Random(1).shuffle(order)
    blocked, picked = set(), []
    for v in order:
        if v in blocked:
            continue
        picked.append(v)
        ring = {v}
        for _ in range(3):
            ring = {u for w in ring for c in cells_of[w] for u in hexes[c]}
        blocked |= ring
        if len(picked) >= want:
            break
    return picked, cells_of


def run(tthex, mesh, nodes_file, work, name, extra):
    log = os.path.join(work, name + ".jsonl")
    js = os.path.join(work, name + ".json")
    subprocess.run([tthex, "coarsen", mesh, "-o", os.path.join(work, name + ".tth"),
                    "--nodes", nodes_file, "--n", "8", "--log", log, "--json", js]
                   + extra, check=True, stdout=subprocess.DEVNULL)
    first = {}
    for line in open(log):
        a = json.loads(line)
        if a["node"] not in first or (a["outcome"] == "merged"
                                      and first[a["node"]]["outcome"] != "merged"):
            first.setdefault(a["node"], a)
            if a["outcome"] == "merged":
                first[a["node"]] = a
    return first, json.load(open(js))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    mesh = sys.argv[1]
    want = int(sys.argv[2]) if len(sys.argv) > 2 else 3000
    tthex = os.environ.get("TTHEX", os.path.join(os.path.dirname(__file__), "..", "build", "tthex"))
    hexes = read_tth(mesh)
    kind = {}
    for q in hexes:
        for k, v in enumerate(q):
            if kind.setdefault(v, KIND[k]) != KIND[k]:
                sys.exit(f"coarsen_bound.py: {mesh}: node {v} is a {kind[v]} and a "
                         f"{KIND[k]}: not a diced mesh as dice() numbers it")
    picked, _ = sample(hexes, len(kind), want)
    per_kind = collections.Counter(kind.values())
    work = tempfile.mkdtemp()
    nodes_file = os.path.join(work, "sample.nodes")
    with open(nodes_file, "w") as f:
        f.write("\n".join(str(v) for v in picked) + "\n")
    print(f"{mesh}: {len(hexes)} hexes; nodes " + ", ".join(
        f"{k} {per_kind[k]}" for k in ("vertex", "edge", "face", "centre"))
          + f"; sample {len(picked)} (3 rings apart)")
    runs = [("valid", ["--min-quality", "0", "--no-repair"]),
            ("floor", ["--no-repair"]), ("repair", [])]
    for name, extra in runs:
        first, js = run(tthex, mesh, nodes_file, work, name, extra)
        bound = 0.0
        print(f"  {name} (floor {js['quality_floor']:.3g}):")
        for k in ("vertex", "edge", "face", "centre"):
            got = [first[v] for v in picked if kind[v] == k and v in first]
            if not got:
                continue
            merged = [a for a in got if a["outcome"] == "merged"]
            removed = sum(len(a["elements"]) - 1 for a in merged) / len(got)
            sizes = collections.Counter(len(a["elements"]) for a in merged)
            rules = collections.Counter(a["rule"] for a in got if a["outcome"] != "merged")
            bound += per_kind[k] * removed
            print(f"    {k:7} {len(got):5} tried, {100 * len(merged) / len(got):5.1f} % merge "
                  f"(sizes {dict(sorted(sizes.items()))}), {removed:.3f} hexes per node; "
                  + ", ".join(f"{r} {n}" for r, n in rules.most_common(3)))
        print(f"    bound for one pass: {100 * bound / len(hexes):.1f} % of the hexes")
        wedge = [a for a in first.values() if a["outcome"] != "merged"
                 and a["rule"] == "verification: wedge" and len(a.get("elements", [])) == 2]
        same = sum((a["elements"][0] - 1) // 4 == (a["elements"][1] - 1) // 4 for a in wedge)
        if wedge:
            print(f"    wedge refusals of pairs: {len(wedge)}, the two hexes of one tet in {same}")
        pairs = [a for a in first.values() if a["outcome"] == "merged" and len(a["elements"]) == 2]
        across = [a for a in pairs if (a["elements"][0] - 1) // 4 != (a["elements"][1] - 1) // 4
                  and hexes[a["elements"][0] - 1][0] == hexes[a["elements"][1] - 1][0]]
        print(f"    merged pairs: {len(pairs)}, of two tets' hexes at one tet vertex {len(across)}")
    vertex_bound(hexes, per_kind["vertex"])


def vertex_bound(hexes, nv):
    """Every merge of input hexes is of hexes at one tet vertex a (a pair of
    two tets across a face at a, a 2x2 block of the 4 tets around an edge at
    a, a 2x2x2 block of 8 tets around a), and moves a, which then hangs: a
    later move of it is refused. So a vertex gives at most one merge: 7 hexes
    if 8 tets meet at it with 4 around each of its edges, 3 if 4 tets meet
    around one of its edges, else 1."""
    tets = collections.Counter(q[0] for q in hexes)
    around = collections.Counter((q[0], q[k]) for q in hexes for k in (1, 3, 4))
    four = collections.defaultdict(int)
    for (a, _), n in around.items():
        four[a] += n == 4
    best = collections.Counter()
    for a, n in tets.items():
        edges = sum(1 for (b, _) in around if b == a) if n == 8 else 0
        best[7 if n == 8 and four[a] == edges == 6 else 3 if four[a] else 1 if n >= 2 else 0] += 1
    total = sum(k * n for k, n in best.items())
    print(f"  vertex bound: {nv} tet vertices, of which {best[7]} could take a 2x2x2 "
          f"block, {best[3]} a 2x2 block, {best[1]} a pair: merges of the input's "
          f"hexes remove at most {total} hexes, {100 * total / len(hexes):.1f} % "
          f"(pairs alone {100 * (best[7] + best[3] + best[1]) / len(hexes):.1f} %)")


if __name__ == "__main__":
    main()
