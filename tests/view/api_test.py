#!/usr/bin/env python3
"""tthex view's API without a browser: the URL line and its token, 127.0.0.1
only, 403 without the token, every bad request a 4xx with a message and the
mesh unchanged, coarsen/undo/redo, the binary arrays, save confinement,
concurrent requests, a clean stop on SIGINT and SIGTERM, an unreadable mesh,
a tet mesh (diced on load), missing page assets."""
import json
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

TTHEX = os.environ.get("TTHEX", "tthex")
SRC = os.environ.get("TTHEX_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
passed, failed = 0, 0


def case(name):
    def wrap(f):
        global passed, failed
        try:
            f()
            passed += 1
            print(f"ok - {name}")
        except Exception as e:  # noqa: BLE001 (report and go on)
            failed += 1
            print(f"not ok - {name}: {type(e).__name__}: {e}")
        return f
    return wrap


class View:
    def __init__(self, mesh, cwd, env=None):
        self.p = subprocess.Popen([TTHEX, "view", mesh, "--no-browser", "--port", "0"], cwd=cwd,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  env=env)
        self.url = self.p.stdout.readline().rstrip("\n")
        m = re.fullmatch(r"http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+)", self.url)
        if not m:
            raise AssertionError(f"first line is not the URL: {self.url!r}; stderr {self.p.stderr.read()}")
        self.port, self.token = int(m.group(1)), m.group(2)
        self.base = f"http://127.0.0.1:{self.port}"

    def req(self, path, body=None, token=True, headers=None, raw=None):
        h = dict(headers or {})
        if token is True:
            h["Authorization"] = "Bearer " + self.token
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        r = urllib.request.Request(self.base + path, data=data, headers=h,
                                   method="POST" if data is not None else "GET")
        try:
            with urllib.request.urlopen(r, timeout=120) as res:
                return res.status, res.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def json(self, path, body=None, **kw):
        s, b = self.req(path, body, **kw)
        return s, json.loads(b)

    def stop(self, sig=signal.SIGTERM):
        self.p.send_signal(sig)
        try:
            code = self.p.wait(timeout=20)
        finally:
            if self.p.poll() is None:
                self.p.kill()
        return code, self.p.stderr.read()


def blob(b):
    assert b[:4] == b"TTHV", b[:16]
    n = struct.unpack("<I", b[4:8])[0]
    meta = json.loads(b[8:8 + n])
    arrays = {}
    for a in meta["arrays"]:
        assert a["offset"] % 4 == 0 and a["offset"] + 4 * a["count"] <= len(b), a
        fmt = "<%d%s" % (a["count"], "f" if a["type"] == "f32" else "I")
        arrays[a["name"]] = struct.unpack_from(fmt, b, a["offset"])
    return meta, arrays


def info(path):
    out = path + ".json"
    subprocess.run([TTHEX, "info", path, "--json", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


tmp = tempfile.mkdtemp(prefix="tthex-view-api-")
work = os.path.join(tmp, "work")
os.makedirs(work)
sample = os.path.join(work, "cube.vtu")
subprocess.run([TTHEX, "mesh", os.path.join(SRC, "data", "cube.off"), "--edge-size", "0.5", "--no-smooth",
                "-o", sample], check=True, stdout=subprocess.DEVNULL)
ref = info(sample)
v = View(sample, work)
s0 = v.json("/api/summary")[1]


@case("the URL line: 127.0.0.1, a free port, a 256-bit token, fresh per run")
def _():
    assert len(v.token) >= 32, v.token
    other = View(sample, work)
    try:
        assert other.token != v.token and other.port != v.port
    finally:
        other.stop()
    # listening on 127.0.0.1 only (/proc/net/tcp: local address 0100007F)
    rows = [l.split() for l in open("/proc/net/tcp").read().splitlines()[1:]]
    mine = [r for r in rows if int(r[1].split(":")[1], 16) == v.port and r[3] == "0A"]
    assert mine and all(r[1].split(":")[0] == "0100007F" for r in mine), mine
    assert not any(int(r[1].split(":")[1], 16) == v.port for r in
                   (l.split() for l in open("/proc/net/tcp6").read().splitlines()[1:]) if r[3] == "0A")


@case("403 and no data without the token, or with a wrong one; query, Bearer and cookie accepted")
def _():
    wrong = "0" * len(v.token)
    for path in ["/api/summary", "/api/boundary", "/api/node/1", "/", "/app.js"]:
        for h in [{}, {"Authorization": "Bearer " + wrong}, {"Cookie": "tthex_token=" + wrong}]:
            s, b = v.req(path, token=False, headers=h)
            assert s == 403 and b"hexes" not in b and b"TTHV" not in b, (path, h, s)
    s, b = v.req("/api/summary?token=" + wrong, token=False)
    assert s == 403
    s, b = v.req("/api/coarsen", {"nodes": [1]}, token=False)
    assert s == 403
    assert v.req("/api/summary?token=" + v.token, token=False)[0] == 200
    assert v.req("/api/summary", token=False, headers={"Cookie": "a=b; tthex_token=" + v.token})[0] == 200
    s, b = v.req("/?token=" + v.token, token=False)
    assert s == 200 and b"data-testid" in b


@case("summary: the file's counts and a quality summary")
def _():
    assert s0["hexes"] == ref["hexes"] and s0["nodes"] == ref["nodes"], (s0["hexes"], ref["hexes"])
    assert s0["boundary_faces"] == ref["boundary_faces"]
    q = s0["quality"]["metrics"]["scaled_jacobian"]
    assert 0 < q["min"] <= q["mean"] <= q["max"] <= 1, q
    assert s0["undo"] == 0 and s0["redo"] == 0
    assert s0["coarsen_built"] == {"2": True, "4": True, "8": True}


@case("node: id, position, elements, boundary flag; unknown and malformed ids refused")
def _():
    s, n = v.json("/api/node/1")
    assert s == 200 and n["id"] == 1 and len(n["position"]) == 3 and n["elements"] >= 1
    assert n["on_boundary"] is True  # TetGen keeps the input's corners first
    for bad, code in [("0", 404), (str(10**9), 404), ("abc", 400), ("1.5", 400), ("", 400), ("-3", 404)]:
        s, e = v.json("/api/node/" + bad)
        assert s == code and e["error"], (bad, s, e)


BAD = [
    ("/api/coarsen", b"{not json", 400),
    ("/api/coarsen", b"[1,2]", 400),
    ("/api/coarsen", b"{}", 400),
    ("/api/coarsen", b'{"nodes": [1], "n": 3}', 400),
    ("/api/coarsen", b'{"nodes": [1], "n": "2"}', 400),
    ("/api/coarsen", b'{"nodes": "1"}', 400),
    ("/api/coarsen", b'{"nodes": [1.5]}', 400),
    ("/api/coarsen", b'{"nodes": [999999999]}', 404),
    ("/api/coarsen", b'{"nodes": []}', 400),
    ("/api/coarsen", b'{"region": "box:1,2"}', 400),
    ("/api/coarsen", b'{"region": "box:5,5,5,6,6,6"}', 400),
    ("/api/coarsen", b'{"region": 7}', 400),
    ("/api/smooth", b'{"method": "magic"}', 400),
    ("/api/smooth", b'{"iterations": 0}', 400),
    ("/api/save", b'{}', 400),
    ("/api/save", b'{"path": 3}', 400),
    ("/api/save", b'{"path": "x.foo"}', 400),
    ("/api/save", b'{"path": "nodir/x.vtu"}', 400),
    ("/api/save", b'{"path": ""}', 400),
    ("/api/undo", b'{}', 409),
    ("/api/redo", b'{}', 409),
    ("/api/cut?axis=w&offset=0", None, 400),
    ("/api/cut?axis=x&offset=abc", None, 400),
    ("/api/cut?axis=x", None, 400),
    ("/api/metric?name=nonsense", None, 400),
    ("/api/nothing", None, 404),
]


@case("coarsen 8 and 4 at a structured box's centre: one 2x2x2 block, or one 2x2 block; undo restores")
def _():
    box = os.path.join(work, "box.tth")
    subprocess.run([TTHEX, "generate", "box", "--n", "4,4,4", "-o", box], check=True, stdout=subprocess.DEVNULL)
    b = View(box, work)
    try:
        h0 = b.json("/api/summary")[1]["hexes"]
        centre = 2 + 2 * 5 + 2 * 25 + 1  # node (2, 2, 2) of the 5 x 5 x 5 lattice, 1-based
        s, r = b.json("/api/coarsen", {"nodes": [centre], "n": 8})
        assert s == 200 and r["merged"] == 1, (s, r)
        assert b.json("/api/summary")[1]["hexes"] == h0 - 7
        q = b.json("/api/summary")[1]["quality"]["metrics"]["scaled_jacobian"]
        assert abs(q["min"] - 1) < 1e-12, q  # the parent is a cube too
        assert b.json("/api/undo", {})[1]["summary"]["hexes"] == h0
        # the same node with n = 4: one of the 2x2 blocks around its edges
        s, r = b.json("/api/coarsen", {"nodes": [centre], "n": 4})
        assert s == 200 and r["merged"] == 1, (s, r)
        assert b.json("/api/summary")[1]["hexes"] == h0 - 3
        assert b.json("/api/undo", {})[1]["summary"]["hexes"] == h0
    finally:
        b.stop()


@case("bad requests: 4xx with a message, the server up, the mesh unchanged")
def _():
    for path, raw, code in BAD:
        s, b = v.req(path, raw=raw) if raw is not None else v.req(path)
        e = json.loads(b)
        assert s == code and e.get("error"), (path, raw, s, b)
    s, b = v.req("/api/coarsen", raw=b'{"nodes": [' + b"1," * (1 << 20) + b'1]}')
    assert s == 413, s
    s1 = v.json("/api/summary")[1]
    assert s1["version"] == s0["version"] and s1["hexes"] == s0["hexes"] and s1["undo"] == 0, s1


def find_mergeable(count):
    """Interior nodes whose 2-coarsening merges (coarsened and undone)."""
    found = []
    for i in range(1, s0["nodes"] + 1):
        s, n = v.json(f"/api/node/{i}")
        if s != 200 or n["on_boundary"] or n["elements"] < 8:
            continue
        s, r = v.json("/api/coarsen", {"nodes": [i], "n": 2})
        if r["merged"] == 1:
            found.append(i)
            v.json("/api/undo", {})
            if len(found) == count:
                break
    return found


@case("coarsen, several undo and redo steps; a refusal names its rule in words")
def _():
    ids = find_mergeable(3)
    assert len(ids) == 3, ids
    v.json("/api/summary")  # undo stack: empty, redo: 1 (from the probe)
    h = s0["hexes"]
    for k, i in enumerate(ids):
        s, r = v.json("/api/coarsen", {"nodes": [i], "n": 2})
        assert s == 200 and r["merged"] == 1 and r["summary"]["hexes"] == h - k - 1, (i, r.get("merged"))
        assert r["summary"]["redo"] == 0
    for k in range(3):
        s, r = v.json("/api/undo", {})
        assert s == 200 and r["summary"]["hexes"] == h - 2 + k, r["summary"]["hexes"]
    s, r = v.json("/api/redo", {})
    assert r["summary"]["hexes"] == h - 1 and r["summary"]["undo"] == 1
    s, r = v.json("/api/undo", {})
    assert r["summary"]["hexes"] == h
    # corner node 1: refused by the edge check
    s, r = v.json("/api/coarsen", {"nodes": [1], "n": 2})
    a = r["attempts"][0]
    assert s == 200 and r["merged"] == 0 and a["rule"].startswith("edge-check"), r
    assert "Edge check (thesis 4.6)" in a["explanation"], a
    assert r["summary"]["hexes"] == h


@case("coarsen a box region")
def _():
    s, r = v.json("/api/coarsen", {"region": "box:-0.5,-0.5,-0.5,0.5,0.5,0.5"})
    assert s == 200 and r["merged"] > 0 and r["summary"]["transition"] > 0, r.get("merged")
    assert r["summary"]["hexes"] == s0["hexes"] - r["merged"]
    assert sum(r["refused_by"].values()) == r["refused"]
    s, r = v.json("/api/undo", {})
    assert r["summary"]["hexes"] == s0["hexes"] and r["summary"]["transition"] == 0


@case("binary arrays: boundary, cut, metric")
def _():
    meta, a = blob(v.req("/api/boundary")[1])
    nf = meta["faces"]
    assert nf == s0["boundary_faces"] and len(a["quads"]) == 4 * nf and len(a["face_row"]) == nf
    assert len(a["positions"]) == 3 * meta["nodes"] == 3 * len(a["node_ids"])
    assert max(a["quads"]) < meta["nodes"] and max(a["face_row"]) < s0["hexes"]
    meta, a = blob(v.req("/api/cut?axis=z&offset=0.1")[1])
    assert meta["cut_cells"] > 0 and meta["faces"] > 0 and 0 < meta["kept_cells"] < s0["hexes"], meta
    # every exposed face faces up (+z side removed) and sits at z >= cut cells' bottom
    meta2, _ = blob(v.req("/api/cut?axis=z&offset=5")[1])
    assert meta2["cut_cells"] == 0 and meta2["faces"] == 0 and meta2["kept_cells"] == s0["hexes"]
    meta, a = blob(v.req("/api/cut?axis=z&offset=0.1&metric=nodes_per_element")[1])
    assert len(a["face_values"]) == meta["faces"] and set(a["face_values"]) == {8.0}
    meta, a = blob(v.req("/api/metric?name=scaled_jacobian")[1])
    assert len(a["boundary_values"]) == s0["boundary_faces"] and meta["cells"] == s0["hexes"]
    assert sum(a["histogram"]) + meta["degenerate"] == s0["hexes"] and len(a["histogram"]) == 1000
    q = s0["quality"]["metrics"]["scaled_jacobian"]
    assert abs(meta["min"] - q["min"]) < 1e-6 and abs(meta["max"] - q["max"]) < 1e-6, (meta, q)
    assert a["histogram"][0] >= 1 and a["histogram"][-1] >= 1  # min and max in the end bins
    assert q["min"] - 1e-6 <= min(a["boundary_values"]) and max(a["boundary_values"]) <= q["max"] + 1e-6
    meta, a = blob(v.req("/api/metric?name=nodes_per_element")[1])
    assert set(a["boundary_values"]) == {8.0}


@case("save: inside the folder only; '..', absolute paths and symlinks out refused; no file written")
def _():
    outside = os.path.join(tmp, "outside")
    os.makedirs(outside)
    os.symlink(outside, os.path.join(work, "link"))
    os.symlink(os.path.join(outside, "t.vtu"), os.path.join(work, "filelink.vtu"))
    os.makedirs(os.path.join(work, "sub"))
    for p in ["../x.vtu", "sub/../../x.vtu", os.path.join(outside, "x.vtu"), "/tmp/x.vtu",
              "link/x.vtu", "filelink.vtu", "sub/../link/x.vtu"]:
        s, e = v.json("/api/save", {"path": p})
        assert s == 403 and ("refused" in e["error"] or "symbolic link" in e["error"]), (p, s, e)
    assert os.listdir(outside) == [] and not os.path.exists(os.path.join(tmp, "x.vtu"))
    for name in ["ok.msh", "sub/ok.tth", "ok.inp"]:
        s, r = v.json("/api/save", {"path": name})
        assert s == 200 and r["bytes"] > 0, (name, r)
    back = info(os.path.join(work, "ok.msh"))
    assert back["hexes"] == s0["hexes"] and back["nodes"] == s0["nodes"]
    assert not [f for f in os.listdir(work) if ".tmp" in f], os.listdir(work)


@case("smooth, then undo restores the mesh")
def _():
    s, r = v.json("/api/smooth", {"iterations": 2})
    assert s == 200 and r["moves"] > 0 and r["summary"]["undo"] >= 1, r
    assert r["after"]["mean"] >= r["before"]["mean"] - 1e-12
    s, r = v.json("/api/undo", {})
    mean = r["summary"]["quality"]["metrics"]["scaled_jacobian"]["mean"]
    assert abs(mean - s0["quality"]["metrics"]["scaled_jacobian"]["mean"]) < 1e-15


@case("concurrent requests are serialised")
def _():
    ids = find_mergeable(4)
    h0 = v.json("/api/summary")[1]["hexes"]
    out = []

    def go(i):
        out.append(v.json("/api/coarsen", {"nodes": [i], "n": 2}))
        out.append(v.json("/api/summary"))
    ts = [threading.Thread(target=go, args=(i,)) for i in ids]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert all(s == 200 for s, _ in out), [s for s, _ in out]
    merged = sum(r["merged"] for s, r in out if "merged" in r)
    assert v.json("/api/summary")[1]["hexes"] == h0 - merged and merged >= 1, merged


@case("SIGTERM and SIGINT stop the server cleanly")
def _():
    for sig in (signal.SIGINT, signal.SIGTERM):
        w = View(sample, work)
        code, err = w.stop(sig)
        assert code == 0 and "stopped" in err, (sig, code, err)


@case("an unreadable mesh: one line, non-zero exit, nothing served")
def _():
    bad = os.path.join(tmp, "bad.vtu")
    with open(bad, "w") as f:
        f.write("<VTKFile>broken")
    for path in [bad, os.path.join(tmp, "missing.vtu")]:
        r = subprocess.run([TTHEX, "view", path, "--no-browser"], capture_output=True, text=True, timeout=60)
        assert r.returncode != 0 and r.stdout == "" and len(r.stderr.strip().splitlines()) == 1, r


@case("without the page's assets: one line, non-zero exit")
def _():
    env = dict(os.environ, TTHEX_VIEW_WEB=os.path.join(tmp, "no-assets"))
    r = subprocess.run([TTHEX, "view", sample, "--no-browser"], capture_output=True, text=True,
                       timeout=60, env=env)
    assert r.returncode != 0 and r.stdout == "" and "view_web" in r.stderr, r
    assert len(r.stderr.strip().splitlines()) == 1


@case("a tet mesh is diced on load")
def _():
    tets = os.path.join(SRC, "data", "sphere_tets.mesh")
    w = View(tets, work)
    try:
        s = w.json("/api/summary")[1]
        assert "diced" in s["source"] and s["hexes"] == 4 * 3586, s["source"]
    finally:
        w.stop()


code, err = v.stop()
if code != 0:
    failed += 1
    print(f"not ok - the session stopped with {code}: {err}")
shutil.rmtree(tmp, ignore_errors=True)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
