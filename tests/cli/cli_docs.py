#!/usr/bin/python3
"""docs/cli.md against the tthex binary, so that the two cannot drift:

1. every `tthex COMMAND --help` (generated from the table the parser reads)
   and `tthex --help` appear verbatim in docs/cli.md, in the fenced block
   after the line `<!-- tthex COMMAND --help -->`;
2. every --json key that a command writes is in the JSON table of docs/cli.md
   for that command, and every key the table gives a command is written by
   one of the runs below (nested keys as `parent.child`; the objects keyed by
   names, such as `seconds` by stage, are not descended into);
3. the TetGen switches documented in `tthex mesh --help` are the ones passed,
   as `tetgen_switches` reports them.

`tests/cli/cli_docs.py --update` rewrites the help blocks of docs/cli.md
from the binary (the JSON table is written by hand).

Env: TTHEX = the tthex binary, TTHEX_SRC = repo root. Prints one line per
check and 'N passed, M failed'; exits non-zero on any failure.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

TTHEX = os.environ.get("TTHEX", "tthex")
SRC = os.environ.get("TTHEX_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
DOC = os.path.join(SRC, "docs", "cli.md")
DATA = os.path.join(SRC, "data")
# objects whose keys are names (stages, metrics, rules, material ids)
NAMED = {"seconds", "metrics", "refused_by", "block_refused_by", "materials",
         "stage_quality"}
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


def run(*args, stdout=False):
    r = subprocess.run([TTHEX, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("tthex %s: exit %d: %s" % (" ".join(args), r.returncode,
                                                       r.stderr.strip()))
    return r.stdout


def commands():
    out = run("--help")
    names = re.findall(r"^  ([a-z]+)  ", out.split("commands:", 1)[1], re.M)
    return out, names


HELP_BLOCK = re.compile(r"(<!-- (tthex(?: [a-z]+)? --help) -->\n```text\n)(.*?)(```)", re.S)


def check_help(update):
    overview, names = commands()
    helps = {"tthex --help": overview}
    for n in names:
        helps["tthex %s --help" % n] = run(n, "--help")
    doc = open(DOC).read()
    if update:
        doc = HELP_BLOCK.sub(lambda m: m.group(1) + helps.get(m.group(2), m.group(3)) + m.group(4), doc)
        open(DOC, "w").write(doc)
    found = {m.group(2): m.group(3) for m in HELP_BLOCK.finditer(doc)}
    check(len(names) >= 10, "tthex --help lists the commands: %s" % " ".join(names))
    for what, text in helps.items():
        if what not in found:
            check(False, "docs/cli.md has no block <!-- %s --> (add it, then --update)" % what)
            continue
        same = found[what] == text
        if not same:
            a, b = found[what].splitlines(), text.splitlines()
            diff = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), min(len(a), len(b)))
            print("     first difference at line %d:\n     docs:   %r\n     binary: %r" % (
                diff + 1, a[diff] if diff < len(a) else "", b[diff] if diff < len(b) else ""))
        check(same, "docs/cli.md has `%s` as the binary prints it%s" % (
            what, "" if same else " (tests/cli/cli_docs.py --update)"))
    for what in found:
        check(what in helps, "docs/cli.md's block `%s` is a command" % what)
    return names


def keys(d, prefix=""):
    r = set()
    for k, v in d.items():
        r.add(prefix + k)
        if isinstance(v, dict) and k not in NAMED:
            r |= keys(v, prefix + k + ".")
    return r


def documented_keys():
    """{command: set of keys} from the table under '## JSON summaries'."""
    doc = open(DOC).read()
    sec = doc.split("## JSON summaries", 1)
    if len(sec) < 2:
        return {}
    table = {}
    for line in sec[1].split("\n## ", 1)[0].splitlines():
        cols = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cols) < 3 or not cols[0].startswith("`"):
            continue
        ks = re.findall(r"`([^`]+)`", cols[0])
        for cmd in re.split(r",\s*", cols[1]):
            cmd = cmd.split()[0] if cmd.split() else ""
            table.setdefault(cmd, set()).update(ks)
    return table


def json_runs(tmp):
    """{command: [json objects]} from runs that between them write every key."""
    j = lambda *p: os.path.join(tmp, *p)
    out = {}

    def add(cmd, args, path=None):
        s = run(cmd, *args)
        out.setdefault(cmd, []).append(json.loads(s) if path is None else json.load(open(path)))

    cube = os.path.join(DATA, "cube.off")
    add("mesh", [cube, "-o", j("m.vtu"), "--tets", j("t.vtu"), "--quality", "--remesh", "--json", j("m1.json")], j("m1.json"))
    add("mesh", [cube, "-o", j("m.tth"), "--no-smooth", "--json", j("m2.json")], j("m2.json"))
    add("mesh", [cube, "-o", j("m3.tth"), "--no-smooth", "--mesher", "cgal", "--edge-size", "0.5", "--json", j("m3.json")], j("m3.json"))
    add("mesh", [cube, "-o", j("g.tth"), "--edge-size", "0.6", "--size", "sphere:0,0,0,0.3:0.2",
                 "--iterations", "1", "--grade", "--export", j("g.inp"), "--json", j("m4.json")],
        j("m4.json"))
    add("dice", [j("t.vtu"), "-o", j("d.tth"), "--check", "--json", j("d1.json")], j("d1.json"))
    # one tet and a node no tet uses: repairable
    with open(j("u.node"), "w") as f:
        f.write("5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 2 2 2\n")
    with open(j("u.ele"), "w") as f:
        f.write("1 4 0\n1 1 2 3 4\n")
    add("dice", [j("u.ele"), "-o", j("d2.tth"), "--repair", "--quality", "--json", j("d2.json")],
        j("d2.json"))
    add("smooth", [j("d.tth"), "-o", j("s.tth"), "--json", j("s.json")], j("s.json"))
    add("quality", [j("s.tth"), "--json", j("q1.json")], j("q1.json"))
    add("quality", [j("t.vtu"), "--json", j("q2.json")], j("q2.json"))
    run("generate", "box", "--n", "6,4,4", "-o", j("b.tth"))
    add("coarsen", [j("b.tth"), "-o", j("c.tth"), "--all", "--json", j("c.json")], j("c.json"))
    add("coarsen", [j("b.tth"), "-o", j("c2.tth"), "--all", "--target-hexes", "60",
                    "--json", j("c2.json")], j("c2.json"))
    add("export", [j("c.tth"), "-o", j("c.inp"), "--json", j("e.json")], j("e.json"))
    add("verify", [j("c.tth"), "--json", j("v.json")], j("v.json"))
    add("info", [cube, "--json", j("i1.json")], j("i1.json"))
    add("info", [j("t.vtu"), "--json", j("i2.json")], j("i2.json"))
    add("info", [os.path.join(DATA, "box_static.inp"), "--json", j("i3.json")], j("i3.json"))
    add("info", [j("c.tth"), "--json", j("i4.json")], j("i4.json"))
    add("convert", [j("c.tth"), j("c.vtu"), "--json"])
    return out


def check_json(names, tmp):
    doc = documented_keys()
    check(bool(doc), "docs/cli.md has a '## JSON summaries' table")
    runs = json_runs(tmp)
    for cmd in names:
        if cmd not in runs:
            has_json = "--json" in run(cmd, "--help")
            check(not has_json and cmd not in doc,
                  "%s: no --json, no keys documented" % cmd if not has_json else
                  "%s has --json: the test must run it" % cmd)
            continue
        written = set().union(*(keys(d) for d in runs[cmd]))
        documented = doc.get(cmd, set())
        missing = sorted(written - documented)
        check(not missing, "%s: every key written is documented%s" % (
            cmd, "" if not missing else "; not documented: " + ", ".join(missing)))
        unknown = sorted(documented - written)
        check(not unknown, "%s: every key documented is written%s" % (
            cmd, "" if not unknown else "; never written: " + ", ".join(unknown)))


def expand(template, values):
    """Expands [..] groups (kept when every <NAME> inside has a value)."""
    def group(s, i):
        out, ok = "", True
        while i < len(s):
            c = s[i]
            if c == "[":
                sub, i, sub_ok = group(s, i + 1)
                if sub_ok:
                    out += sub
                continue
            if c == "]":
                return out, i + 1, ok
            if c == "<":
                e = s.index(">", i)
                v = values.get(s[i + 1:e])
                ok = ok and v is not None
                out += v or ""
                i = e + 1
                continue
            out += c
            i += 1
        return out, i, ok
    return group(template, 0)[0]


def check_switches(tmp):
    h = run("mesh", "--help")
    m = re.search(r"switches: -(\S+?)( with|:)", h.replace("\n", " "))
    if not check(m is not None, "tthex mesh --help gives TetGen's switches"):
        return
    template = m.group(1)
    cube = os.path.join(DATA, "cube.off")
    p = "1250000"  # the default --max-hexes, 20,000,000, over 16
    cases = [
        ([], {"Q": "1.2", "MAX": "140", "P": p}),
        (["--radius-edge", "1.5", "--min-dihedral", "12", "--max-dihedral", "0"],
         {"Q": "1.5", "MIN": "12", "P": p}),
        (["--radius-edge", "0", "--max-dihedral", "150"], {"MAX": "150", "P": p}),
        (["--max-volume", "0.5", "--max-hexes", "1600"],
         {"Q": "1.2", "V": "0.5", "MAX": "140", "P": "100"}),
        (["--remesh"], {"Y": "Y", "Q": "1.2", "MAX": "140", "P": p}),
    ]
    for args, values in cases:
        js = os.path.join(tmp, "sw.json")
        run("mesh", cube, "-o", os.path.join(tmp, "sw.tth"), "--no-smooth", "--json", js, *args)
        got = json.load(open(js))["tetgen_switches"]
        want = expand(template, values)
        check(got == want, "mesh %s: tetgen -%s, documented -%s" % (" ".join(args) or "(defaults)",
                                                                     got, want))


def main():
    update = "--update" in sys.argv[1:]
    names = check_help(update)
    with tempfile.TemporaryDirectory(prefix="tthex_docs_") as tmp:
        for f in (lambda: check_json(names, tmp), lambda: check_switches(tmp)):
            try:
                f()
            except Exception as e:  # a crash of a check is a failure
                check(False, "raised %r" % e)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
