#!/usr/bin/env python3
"""The rooms' include rules of docs/architecture.md, checked on the sources:
every #include "room/..." of a file must name its own room or one that its
room may use; private *_detail.h headers only from their own room (and
core/hex_jacobian_detail.h from the quality metrics too)."""
import os
import re
import sys

SRC = os.environ.get("TTHEX_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
ALLOWED = {
    "core": set(),
    "surface": {"core"},
    "tetmesh": {"core", "surface"},
    "hexmesh/element": {"core"},
    "hexmesh/quality": {"core"},
    "hexmesh/io": {"core", "tetmesh", "hexmesh/element", "hexmesh/fem"},
    "hexmesh/smooth": {"core", "hexmesh/element", "hexmesh/quality"},
    "hexmesh/coarsen": {"core", "hexmesh/element", "hexmesh/quality", "hexmesh/smooth", "surface"},
    "hexmesh/fem": {"core", "hexmesh/element"},
}
ALLOWED["hexmesh"] = {"core", "surface", "tetmesh"} | {r for r in ALLOWED if r.startswith("hexmesh/")}
# tthex view's server: a front end over every library room, as tools/ is.
ALLOWED["view"] = set(ALLOWED) - {"view"}
# The Python module: a front end over every library room too, not over view.
ALLOWED["python"] = set(ALLOWED) - {"view"}
PRIVATE_EXTRA = {"core/hex_jacobian_detail.h": {"hexmesh/quality"}}


def room_of(rel):
    d = os.path.dirname(rel)
    return d if d in ALLOWED else None


def main():
    bad = []
    checked = 0
    for room in ALLOWED:
        folder = os.path.join(SRC, room)
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".h", ".cpp")):
                continue
            rel = room + "/" + name
            checked += 1
            for n, line in enumerate(open(os.path.join(folder, name)), 1):
                m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                if not m:
                    continue
                inc = m.group(1)
                target = room_of(inc)
                if target is None:
                    bad.append(f"{rel}:{n}: includes {inc}, which is in no room")
                    continue
                if target != room and target not in ALLOWED[room]:
                    bad.append(f"{rel}:{n}: {room} may not include {inc} ({target})")
                if inc.endswith("_detail.h") and target != room and \
                        room not in PRIVATE_EXTRA.get(inc, set()):
                    bad.append(f"{rel}:{n}: private header {inc} from another room")
    for b in bad:
        print(b)
    if checked < 50:
        print(f"only {checked} files found under {SRC}: wrong TTHEX_SRC?")
        bad.append("too few files")
    print(f"{checked} files checked")
    print(f"{0 if bad else 1} passed, {1 if bad else 0} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
