"""tthex from Python: graded all-hex meshes from solids (docs/python.md).

The stages are the C++ library's (``_tthex``, built with pybind11); this file
adds what is Python only: meshio interop and ``mesh()``, the whole pipeline
in one call as ``tthex mesh`` runs it.

Arrays: ``mesh.points`` is an (n, 3) float64 view of the nodes (row i is node
i; after coarsening some rows are dead, see ``node_alive``), ``mesh.hexes``
the (m, 8) uint32 corners of the live cells in VTK_HEXAHEDRON order,
``mesh.slots`` the transition elements' optional nodes as (cell row, slot
8-25, node) rows, ``mesh.materials`` one int32 per cell.
"""

import warnings

from ._tthex import (  # noqa: F401  (the package's API)
    BackendError,
    Error,
    HexMesh,
    InvalidInput,
    IoError,
    Surface,
    TetMesh,
    TopologyError,
    check_solid,
    check_tets,
    coarsen,
    dice,
    export,
    generate_box,
    hex_metric_names,
    mesh3_tetrahedralize,
    quality,
    read,
    read_surface,
    read_tets,
    remesh_surface,
    require_solid,
    smooth,
    tet_metric_names,
    tetrahedralize,
    verify,
    write,
)

# shown as tthex.InvalidInput, tthex.HexMesh, ... (not tthex._tthex.*)
for _cls in (BackendError, Error, HexMesh, InvalidInput, IoError, Surface,
             TetMesh, TopologyError):
    _cls.__module__ = "tthex"

__all__ = [
    "BackendError", "Error", "HexMesh", "InvalidInput", "IoError", "Surface",
    "TetMesh", "TopologyError", "check_solid", "check_tets", "coarsen", "dice",
    "export", "from_meshio", "generate_box", "hex_metric_names", "mesh",
    "mesh3_tetrahedralize",
    "quality", "read", "read_surface", "read_tets", "remesh_surface",
    "require_solid", "smooth", "tet_metric_names", "tetrahedralize",
    "to_meshio", "verify", "write",
]

# The cell-data names the .vtu reader takes a material from, in its order
# (docs/formats.md).
_MATERIAL_NAMES = ("material", "mat", "gmsh:physical", "MaterialIds",
                   "CellEntityIds", "medit:ref")


def mesh(path, *, smooth_method="opt", iterations=15, remesh=False,
         feature_angle=35.0, slide_curved=0.0, progress=None, **tet_options):
    """A solid's surface file (.stl, .off) to a smoothed hex mesh, as
    ``tthex mesh`` does: read, require a solid, remesh (optional),
    tetrahedralize (keyword options of ``tetrahedralize``, ``max_hexes``
    among them: the request is refused with InvalidInput when its hex
    estimate before TetGen, or its count after, exceeds it; default
    20,000,000 as ``--max-hexes``), dice, smooth (``smooth_method=None``:
    the raw dicing; ``slide_curved``: its ``curved_slide_angle``, as
    ``--slide-curved``; 0, the default, keeps the boundary as meshed)."""
    s = read_surface(path)
    require_solid(s, str(path))
    if remesh:
        edge = tet_options.get("edge_size", 0.0)
        s = remesh_surface(s, feature_angle=feature_angle, max_edge=edge,
                           progress=progress)
        # as tthex mesh --remesh: TetGen keeps the remeshed triangles
        tet_options.setdefault("split_boundary", False)
    tets = tetrahedralize(s, progress=progress, **tet_options)
    hexes = dice(tets, progress=progress)
    if smooth_method:
        hexes.report["smooth"] = smooth(hexes, method=smooth_method,
                                        iterations=iterations,
                                        curved_slide_angle=slide_curved,
                                        progress=progress)
    hexes.report["tetgen_switches"] = tets.report["tetgen_switches"]
    topology = hexes.check_topology()  # as tthex mesh checks its result
    if not topology["ok"]:
        raise TopologyError("diced mesh failed its check: " + topology["problems"][0])
    return hexes


def to_meshio(m):
    """A meshio.Mesh of a HexMesh or TetMesh. Hexes are meshio's
    ``hexahedron`` (the 8 corners; never ``hexahedron27``: tthex's optional
    nodes hang on edges and faces, they are not quadratic nodes). Dead nodes
    are dropped; point data ``node_id`` keeps each node's id + 1, cell data
    ``material`` the materials and, for a graded mesh, ``tthex_slots`` (18
    node_ids per cell, 0 = empty) and ``transition`` as tthex's .vtu writes
    them, so ``meshio.write("x.vtu", ...)`` gives a file tthex reads back
    with its transition elements."""
    import meshio
    import numpy as np

    if isinstance(m, TetMesh):
        return meshio.Mesh(np.array(m.points), [("tetra", np.array(m.tets))],
                           cell_data={"material": [m.materials.copy()]})
    if not isinstance(m, HexMesh):
        raise InvalidInput(f"to_meshio: a HexMesh or TetMesh, not {type(m).__name__}")
    alive = m.node_alive
    ids = np.flatnonzero(alive)
    row = np.full(alive.size, -1, dtype=np.int64)
    row[ids] = np.arange(ids.size)
    hexes = row[m.hexes]
    cell_data = {"material": [m.materials.copy()]}
    slots = m.slots
    if slots.size:
        table = np.zeros((m.num_cells, 18), dtype=np.int64)
        table[slots[:, 0], slots[:, 1] - 8] = slots[:, 2] + 1
        cell_data["tthex_slots"] = [table]
        cell_data["transition"] = [(table != 0).any(axis=1).astype(np.uint8)]
    return meshio.Mesh(m.points[ids], [("hexahedron", hexes)],
                       point_data={"node_id": (ids + 1).astype(np.int64)},
                       cell_data=cell_data)


def _block_data(mm, name, block):
    data = mm.cell_data.get(name)
    return None if data is None else data[block]


def from_meshio(mm):
    """The HexMesh (meshio ``hexahedron`` cells) or TetMesh (``tetra``) of a
    meshio.Mesh; other cell kinds (boundary triangles, lines, ...) are
    skipped with a warning. Reads what ``to_meshio`` writes: ``node_id``
    point data as the node ids, ``tthex_slots`` as the transition slots, the
    material from the first of the .vtu reader's names present. Raises
    InvalidInput for both hexes and tets, for ``hexahedron20/27`` (quadratic
    cells, not tthex's transition elements) and for bad arrays."""
    import numpy as np

    kinds = [b.type for b in mm.cells]
    quadratic = sorted({k for k in kinds if k.startswith("hexahedron") and k != "hexahedron"})
    if quadratic:
        raise InvalidInput(f"from_meshio: {', '.join(quadratic)} cells are quadratic "
                           "hexahedra; tthex's 8- to 26-node elements come as "
                           "'hexahedron' with cell data tthex_slots")
    want = "hexahedron" if "hexahedron" in kinds else "tetra"
    if want == "hexahedron" and "tetra" in kinds:
        raise InvalidInput("from_meshio: mixed tets and hexes not supported")
    blocks = [i for i, k in enumerate(kinds) if k == want]
    if not blocks:
        raise InvalidInput(f"from_meshio: no hexahedron or tetra cells (has {kinds})")
    skipped = sorted(set(kinds) - {want})
    if skipped:
        warnings.warn(f"from_meshio: skipped the {', '.join(skipped)} cells")
    cells = np.concatenate([np.asarray(mm.cells[i].data) for i in blocks])
    materials = None
    for name in _MATERIAL_NAMES:
        parts = [_block_data(mm, name, i) for i in blocks]
        if all(p is not None for p in parts):
            materials = np.concatenate([np.asarray(p).reshape(-1) for p in parts])
            break
    if want == "tetra":
        return TetMesh(mm.points, cells, materials=materials)
    node_id = mm.point_data.get("node_id")
    node_ids = None if node_id is None else np.asarray(node_id).reshape(-1) - 1
    slots = None
    parts = [_block_data(mm, "tthex_slots", i) for i in blocks]
    if all(p is not None for p in parts):
        if node_ids is None:
            raise InvalidInput("from_meshio: cell data tthex_slots without point data node_id")
        table = np.concatenate([np.asarray(p) for p in parts])
        if table.ndim != 2 or table.shape[1] != 18:
            raise InvalidInput(f"from_meshio: tthex_slots of shape {table.shape}, "
                               f"expected ({cells.shape[0]}, 18)")
        cell, slot = np.nonzero(table)
        named = table[cell, slot] - 1
        order = np.argsort(node_ids, kind="stable")
        pos = np.searchsorted(node_ids[order], named)
        pos = np.minimum(pos, max(order.size - 1, 0))
        found = order.size > 0 and np.all(node_ids[order][pos] == named)
        if not found:
            raise InvalidInput("from_meshio: tthex_slots names a node_id no point has")
        slots = np.stack([cell, slot + 8, order[pos]], axis=1)
    return HexMesh(mm.points, cells, materials=materials, slots=slots,
                   node_ids=node_ids)
