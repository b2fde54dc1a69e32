#!/usr/bin/python3
"""The accuracy study's table (markdown, stdout) and plot (SVG) from the
JSON that bench/accuracy.py writes.

usage: bench/accuracy_report.py RESULT.json OUT.svg
"""
import json
import math
import sys

KINDS = [("uniform", "tthex uniform", "#1f77b4", "circle"),
         ("graded", "tthex graded tets (--size)", "#2ca02c", "square"),
         ("coarsened", "tthex --grade (constraints / exact)", "#d62728", "diamond"),
         ("gmsh", "gmsh 4.8, same size field, subdivided", "#7f7f7f", "triangle"),
         ("uniform q2", "tthex uniform, --radius-edge 2", "#17becf", "circle"),
         ("graded q2", "tthex graded, --radius-edge 2", "#9467bd", "square"),
         ("coarsened q2", "tthex --grade, --radius-edge 2", "#ff7f0e", "diamond")]
TARGET = 3.0  # % error


def table(rows):
    out = ["| case | mesh | sizes (fine -> far) | hexes | nodes | ccx s | result | error % | "
           "u_r error % | min SJ | inverted | patch test |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        res = f"Kt {r['value']:.4f}" if r["case"] == "plate" else f"hoop {r['value']:.2f}"
        eu = f"{r['err_u']:.3f}" if "err_u" in r else "-"
        hexes = str(r["hexes"])
        if "deck_hexes" in r:
            hexes += f" ({r['deck_hexes']} in the deck)"
        out.append("| {} | {} | {} | {} | {} | {:.1f} | {} | {:.2f} | {} | {} | {} | {} |".format(
            r["case"], r["kind"], r["label"], hexes, r["nodes"], r["ccx_seconds"], res,
            r["err"], eu, f"{r['sj_min']:.3f}" if "sj_min" in r else "-",
            r.get("inverted", "-"), r.get("patch_test", "-")))
    return "\n".join(out)


def why(rows):
    """How fine each mesher made the same size field: hexes and mean hex
    edge near the fine surface and far from it."""
    out = ["| case | mesh | sizes | hexes near | mean edge near | hexes far | mean edge far |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        if "(exact)" in r["label"]:
            continue
        out.append(f"| {r['case']} | {r['kind']} | {r['label']} | {r['near_hexes']} | "
                   f"{r['near_edge']:.3f} | {r['far_hexes']} | {r['far_edge']:.3f} |")
    return "\n".join(out)


def coarsening(rows):
    out = ["| case | mesh | sizes | rest before | rest after | ratio reached (goal 0.5) | merged | "
           "refused | stopped by | floor |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        g = r.get("grade")
        if g and "(exact)" not in r["label"]:
            out.append(f"| {r['case']} | {r['kind']} | {r['label']} | {g['rest_hexes_before']} | "
                       f"{g['rest_hexes']} | "
                       f"{g['ratio_reached']:.3f} | {g['merged']} | {g['refused']} | {g['stopped']} | "
                       f"{g['quality_floor']:.2f} |")
    return "\n".join(out)


def hexes_at_target(rows, case, kind):
    """The fewest hexes of a kind with error <= TARGET, or an extrapolation
    along the log-log line of its two finest meshes (marked '~')."""
    pts = sorted((r["hexes"], r["err"]) for r in rows
                 if r["case"] == case and r["kind"] == kind and
                 "(exact)" not in r["label"])
    ok = [n for n, e in pts if e <= TARGET]
    if ok:
        return min(ok), False
    if len(pts) >= 2:
        (n1, e1), (n2, e2) = pts[-2], pts[-1]
        if e2 < e1 and n2 > n1:
            p = math.log(e1 / e2) / math.log(n2 / n1)
            return n2 * (e2 / TARGET) ** (1 / p), True
    return None, False


def targets(rows):
    """Per case and TetGen quality bound: the fewest hexes at <= TARGET of
    each kind, and the two ratios the issue sets targets on."""
    out = ["| case | TetGen bound | fewest hexes at <= 3 %: uniform | graded | --grade | gmsh | "
           "uniform / best tthex graded (target >= 5) | best tthex graded / gmsh (target <= 0.70) |",
           "|---|---|---|---|---|---|---|---|"]
    for case in sorted(set(r["case"] for r in rows), reverse=True):
        for suffix, bound in (("", "-q1.2"), (" q2", "-q2")):
            v = {k: hexes_at_target(rows, case, k + suffix)
                 for k in ("uniform", "graded", "coarsened")}
            v["gmsh"] = hexes_at_target(rows, case, "gmsh")
            if suffix and not any(r["case"] == case and r["kind"].endswith(suffix)
                                  for r in rows):
                continue  # a study run without the -q2 rows

            def fmt(x):
                n, ext = x
                return ("not reached" if n is None else
                        ("~%d (extrapolated)" % n if ext else str(n)))
            best = min((v[k][0] for k in ("graded", "coarsened") if v[k][0] is not None),
                       default=None)
            r1 = "%.2f" % (v["uniform"][0] / best) if best and v["uniform"][0] else "-"
            r2 = "%.2f" % (best / v["gmsh"][0]) if best and v["gmsh"][0] else "-"
            out.append(f"| {case} | {bound} | {fmt(v['uniform'])} | {fmt(v['graded'])} | "
                       f"{fmt(v['coarsened'])} | {fmt(v['gmsh'])} | {r1} | {r2} |")
    return "\n".join(out)


def marker(shape, x, y, c):
    if shape == "circle":
        return f'<circle cx="{x:.1f}" cy="{y:.1f}" r="4" fill="{c}"/>'
    if shape == "square":
        return f'<rect x="{x - 4:.1f}" y="{y - 4:.1f}" width="8" height="8" fill="{c}"/>'
    if shape == "diamond":
        return (f'<polygon points="{x:.1f},{y - 5:.1f} {x + 5:.1f},{y:.1f} {x:.1f},{y + 5:.1f} '
                f'{x - 5:.1f},{y:.1f}" fill="{c}"/>')
    return (f'<polygon points="{x:.1f},{y - 5:.1f} {x + 5:.1f},{y + 4:.1f} {x - 5:.1f},{y + 4:.1f}" '
            f'fill="{c}"/>')


def count(n):
    """An axis label: 2000, 50k, 1M."""
    return f"{n / 1e6:g}M" if n >= 1e6 else f"{n / 1e3:g}k" if n >= 1e4 else f"{n:g}"


def panel(rows, case, x0, title):
    """One log-log panel of error against hexes."""
    w, h, left, top = 400, 300, 60, 40
    pts = [r for r in rows if r["case"] == case]
    ns = [r["hexes"] for r in pts]
    es = [max(r["err"], 1e-3) for r in pts] + [TARGET]
    lx0, lx1 = math.floor(math.log10(min(ns))), math.ceil(math.log10(max(ns)))
    ly0, ly1 = math.floor(math.log10(min(es))), math.ceil(math.log10(max(es)))
    if lx1 == lx0:
        lx1 += 1
    if ly1 == ly0:
        ly1 += 1
    X = lambda n: x0 + left + w * (math.log10(n) - lx0) / (lx1 - lx0)
    Y = lambda e: top + h - h * (math.log10(max(e, 1e-3)) - ly0) / (ly1 - ly0)
    s = [f'<text x="{x0 + left + w / 2}" y="22" text-anchor="middle" font-size="15">{title}</text>',
         f'<rect x="{x0 + left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#000"/>']
    for k in range(lx0, lx1 + 1):
        for m in (1, 2, 5):
            n = m * 10 ** k
            if lx0 <= math.log10(n) <= lx1:
                s.append(f'<line x1="{X(n):.1f}" y1="{top}" x2="{X(n):.1f}" y2="{top + h}" '
                         f'stroke="#ddd"/>')
                s.append(f'<text x="{X(n):.1f}" y="{top + h + 16}" text-anchor="middle" '
                         f'font-size="11">{count(n)}</text>')
    for k in range(ly0, ly1 + 1):
        for m in (1, 2, 5):
            e = m * 10.0 ** k
            if ly0 <= math.log10(e) <= ly1:
                s.append(f'<line x1="{x0 + left}" y1="{Y(e):.1f}" x2="{x0 + left + w}" '
                         f'y2="{Y(e):.1f}" stroke="#ddd"/>')
                s.append(f'<text x="{x0 + left - 6}" y="{Y(e) + 4:.1f}" text-anchor="end" '
                         f'font-size="11">{e:g}</text>')
    s.append(f'<line x1="{x0 + left}" y1="{Y(TARGET):.1f}" x2="{x0 + left + w}" y2="{Y(TARGET):.1f}" '
             'stroke="#000" stroke-dasharray="6,4"/>')
    s.append(f'<text x="{x0 + left + w - 4}" y="{Y(TARGET) - 4:.1f}" text-anchor="end" '
             'font-size="11">3 % target</text>')
    s.append(f'<text x="{x0 + left + w / 2}" y="{top + h + 34}" text-anchor="middle" '
             'font-size="12">hexes (log)</text>')
    s.append(f'<text x="{x0 + 16}" y="{top + h / 2}" text-anchor="middle" font-size="12" '
             f'transform="rotate(-90 {x0 + 16} {top + h / 2})">error % (log)</text>')
    for kind, _, c, shape in KINDS:
        for mode in ("", "(exact)"):
            ks = sorted((r["hexes"], r["err"]) for r in pts if r["kind"] == kind and
                        (("(exact)" in r["label"]) == bool(mode)))
            if not ks:
                continue
            line = " ".join(f"{X(n):.1f},{Y(e):.1f}" for n, e in ks)
            dash = ' stroke-dasharray="3,3"' if mode else ""
            s.append(f'<polyline points="{line}" fill="none" stroke="{c}"{dash}/>')
            s += [marker(shape, X(n), Y(e), c) for n, e in ks]
    return s


def svg(rows, path):
    s = ['<svg xmlns="http://www.w3.org/2000/svg" width="960" height="460" '
         'font-family="sans-serif">', '<rect width="960" height="460" fill="#fff"/>']
    s += panel(rows, "plate", 0, "plate with a hole: Kt (thickness mean)")
    s += panel(rows, "cylinder", 480, "thick cylinder: bore hoop stress")
    for i, (kind, label, c, shape) in enumerate(KINDS):
        x, y = 40 + (i % 3) * 310, 396 + 18 * (i // 3)
        s.append(marker(shape, x, y - 4, c))
        s.append(f'<text x="{x + 10}" y="{y}" font-size="11">{label}</text>')
    s.append("</svg>")
    open(path, "w").write("\n".join(s) + "\n")


def main():
    d = json.load(open(sys.argv[1]))
    rows = d["rows"]
    print(table(rows))
    print()
    print(targets(rows))
    print()
    print(why(rows))
    print()
    print(coarsening(rows))
    print()
    print(f"study time {d['seconds']:.0f} s")
    svg(rows, sys.argv[2])


if __name__ == "__main__":
    main()
